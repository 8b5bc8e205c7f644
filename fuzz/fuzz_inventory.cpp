// parse_inventory (--inventory): its spec is a kit ("basic", "creator1:2") or the path of a CSV
// or JSON file. The input is written to a file whose path is the spec (the file's text is
// what is fuzzed), and, when it names no file, is also given as the spec itself (kits, counts).
#include <filesystem>
#include <system_error>

#include "fuzz_util.hpp"
#include "zomefab/optimize.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace zomefab::fuzz;
  const std::filesystem::path path = scratch_dir() / "inventory.csv";
  write_file(path, data, size);
  (void)zomefab::parse_inventory(path.string());
  const std::string spec = as_string(data, size);
  std::error_code ec;
  // A spec that names a file (even /dev/zero) reads that file: only the input's own file is fuzzed.
  if (spec.find('\0') == std::string::npos && !std::filesystem::exists(spec, ec) && !ec) (void)zomefab::parse_inventory(spec);
  return 0;
}
