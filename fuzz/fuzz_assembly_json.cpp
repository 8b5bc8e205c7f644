// assembly.json as `zomefab validate` reads and checks it (fuzz_validate.hpp): the input is the
// folder's assembly.json beside a fixed pieces.json (which lists a peg, so assembly.json is
// read), and validate_folder runs on the folder: read_assembly, the peg checks and the replay.
#include "fuzz_validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = zomefab::fuzz::validate_fixture(true);
  zomefab::fuzz::write_file(dir / "assembly.json", data, size);
  (void)zomefab::validate_folder(dir);
  return 0;
}
