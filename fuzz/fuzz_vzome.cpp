// parse_vzome on the input as a .vZome document (XML edit history).
#include "fuzz_util.hpp"
#include "zomefab/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)zomefab::parse_vzome(zomefab::fuzz::as_string(data, size));
  return 0;
}
