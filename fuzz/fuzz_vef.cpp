// parse_vef on the input as a VEF document.
#include "fuzz_util.hpp"
#include "zomefab/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)zomefab::parse_vef(zomefab::fuzz::as_string(data, size));
  return 0;
}
