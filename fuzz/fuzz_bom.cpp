// The parts list as `zomefab validate` reads it (fuzz_validate.hpp): the input is written as both
// bom.csv and bom.json of the folder (each reader sees every input; the seeds have one of each
// kind), and validate_folder runs on the folder.
#include "fuzz_validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = zomefab::fuzz::validate_fixture(false);
  zomefab::fuzz::write_file(dir / "bom.csv", data, size);
  zomefab::fuzz::write_file(dir / "bom.json", data, size);
  (void)zomefab::validate_folder(dir);
  return 0;
}
