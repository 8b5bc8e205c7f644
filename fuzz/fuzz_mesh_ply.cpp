// read_mesh on a .ply file (fuzz_mesh.hpp).
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  zomefab::fuzz::read_mesh_bytes(data, size, ".ply");
  return 0;
}
