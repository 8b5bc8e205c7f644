// pieces.json as `zomefab validate` reads and checks it (fuzz_validate.hpp): the input is the
// folder's pieces.json, and validate_folder runs on the folder.
#include "fuzz_validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = zomefab::fuzz::validate_fixture(false);
  zomefab::fuzz::write_file(dir / "pieces.json", data, size);
  (void)zomefab::validate_folder(dir);
  return 0;
}
