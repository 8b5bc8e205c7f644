// read_mesh on a .stl file as the input is (ASCII, or binary, or neither; fuzz_mesh.hpp).
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  zomefab::fuzz::read_mesh_bytes(data, size, ".stl");
  return 0;
}
