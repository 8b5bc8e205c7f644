// read_mesh on a binary .stl file (fuzz_mesh.hpp). A random file's triangle count rarely matches
// its size, so most inputs would stop at that check: here the count in bytes 80..83 is set to
// what the rest of the input holds (and a partial last triangle is dropped). Inputs shorter than
// the 84-byte header, or a count left as the input says, are fuzz_mesh_stl_ascii's.
#include <cstring>
#include <vector>

#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 84) return 0;
  const std::uint32_t count = static_cast<std::uint32_t>((size - 84) / 50);
  std::vector<std::uint8_t> file(data, data + 84 + 50 * static_cast<std::size_t>(count));
  std::memcpy(file.data() + 80, &count, 4);  // little-endian, as the reader assumes
  zomefab::fuzz::read_mesh_bytes(file.data(), file.size(), ".stl");
  return 0;
}
