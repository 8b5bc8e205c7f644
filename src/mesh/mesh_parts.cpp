// PartLocator (mesh_parts.hpp): one inside test per part whose box holds the point.
#include "zomefab/mesh_parts.hpp"

#include <algorithm>
#include <array>
#include <cstddef>

namespace zomefab {

PartLocator::PartLocator(const TriangleMesh& mesh) {
  const std::vector<int> part = triangle_parts(mesh);
  for (int p : part) parts_ = std::max(parts_, p + 1);
  if (parts_ <= 1) return;
  std::vector<TriangleMesh> meshes(static_cast<std::size_t>(parts_));
  // A vertex is in one part only (parts are joined through shared vertices): one index for all.
  std::vector<int> index(mesh.vertices.size(), -1);
  boxes_.resize(static_cast<std::size_t>(parts_));
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto p = static_cast<std::size_t>(part[f]);
    TriangleMesh& m = meshes[p];
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(mesh.triangles[f][static_cast<std::size_t>(k)]);
      if (index[v] < 0) {
        index[v] = static_cast<int>(m.vertices.size());
        m.vertices.push_back(mesh.vertices[v]);
        boxes_[p].extend(mesh.vertices[v]);
      }
      t[static_cast<std::size_t>(k)] = index[v];
    }
    m.triangles.push_back(t);
  }
  surfaces_.reserve(meshes.size());
  for (const TriangleMesh& m : meshes) surfaces_.emplace_back(m);
}

int PartLocator::part_of(const Eigen::Vector3d& p) const {
  if (parts_ <= 1) return parts_ - 1;
  for (std::size_t i = 0; i < surfaces_.size(); ++i)
    if (boxes_[i].contains(p) && surfaces_[i].inside(p)) return static_cast<int>(i);
  return -1;
}

}  // namespace zomefab
