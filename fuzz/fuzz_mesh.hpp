// The mesh targets: the fuzz input, as a file of one extension, through read_mesh and then, when
// it reads, the checks `zomefab info` and `frame` run on it (analyze_mesh, check_usable).
#pragma once
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "zomefab/mesh.hpp"

namespace zomefab::fuzz {

inline void read_mesh_bytes(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::filesystem::path path = scratch_dir() / (std::string("input") + extension);
  write_file(path, data, size);
  std::vector<std::string> warnings;
  const Result<TriangleMesh> mesh = read_mesh(path, &warnings);
  if (!mesh) return;
  const MeshReport report = analyze_mesh(*mesh);
  (void)check_usable(report);
}

}  // namespace zomefab::fuzz
