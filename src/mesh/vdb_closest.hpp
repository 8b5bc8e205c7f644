// Shared by the two OpenVDB translation units (the distance field and the shell). OpenVDB's
// meshToVolume hands each voxel its neighbours' closest triangles and sometimes misses the true
// one, so the stored distances can be too large. This sweeps closest-triangle indices between
// the 26 neighbours of every stored voxel until nothing improves (parallel over leaves, only
// where something changed last sweep). Private to the library.
#pragma once
#include <openvdb/openvdb.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace zomefab::detail {

using Int32Tree = openvdb::FloatTree::ValueConverter<openvdb::Int32>::Type;

using IndexUpdates = std::vector<std::vector<std::pair<openvdb::Index, openvdb::Int32>>>;

// Voxels to look at again, per leaf (bit = voxel offset).
using VoxelMasks = std::vector<openvdb::util::NodeMask<3>>;

// The end of one Jacobi sweep over leaves: writes each leaf's updates (voxel offset, triangle)
// and marks for the next sweep the 26 neighbours of every voxel that changed (visit) and their
// leaves (todo). A voxel none of whose neighbours changed would find what it found last sweep
// (the same candidates against the same start), so the next sweep looks at the marked voxels
// only: the same result as sweeping every voxel of the marked leaves, for far fewer voxels once
// the changes are a thin front. Returns whether anything changed.
inline bool apply_sweep(std::vector<Int32Tree::LeafNodeType*>& leaves, const IndexUpdates& updates,
                        const std::unordered_map<openvdb::Coord, std::size_t>& leaf_of, std::vector<char>& todo, VoxelMasks& visit) {
  using Leaf = Int32Tree::LeafNodeType;
  std::fill(todo.begin(), todo.end(), 0);
  for (auto& m : visit) m.setOff();
  bool any = false;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    if (updates[i].empty()) continue;
    any = true;
    for (const auto& [off, k] : updates[i]) leaves[i]->setValueOnly(off, k);
    // The 27 leaves round this one (index 13 is itself), -1 where there is none.
    const openvdb::Coord o = leaves[i]->origin();
    std::array<long long, 27> near;
    for (int dx = -1, n = 0; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz, ++n) {
          auto f = leaf_of.find(o.offsetBy(8 * dx, 8 * dy, 8 * dz));
          near[static_cast<std::size_t>(n)] = f == leaf_of.end() ? -1 : static_cast<long long>(f->second);
        }
    for (const auto& [off, k] : updates[i]) {
      const openvdb::Coord c = Leaf::offsetToLocalCoord(off);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int x = c.x() + dx, y = c.y() + dy, z = c.z() + dz;
            const int lx = x < 0 ? 0 : x > 7 ? 2 : 1, ly = y < 0 ? 0 : y > 7 ? 2 : 1, lz = z < 0 ? 0 : z > 7 ? 2 : 1;
            const long long j = near[static_cast<std::size_t>(9 * lx + 3 * ly + lz)];
            if (j < 0) continue;
            visit[static_cast<std::size_t>(j)].setOn(Leaf::coordToOffset(openvdb::Coord(x & 7, y & 7, z & 7)));
            todo[static_cast<std::size_t>(j)] = 1;
          }
    }
  }
  return any;
}

// dist2(p, k): squared distance from index-space point p to triangle k (k < ntri).
// Returns the number of sweeps made (at most max_sweeps).
template <class Dist2>
int propagate_closest_triangles(openvdb::FloatTree& dist, Int32Tree& index, openvdb::Int32 ntri, const Dist2& dist2,
                                int max_sweeps = 200) {
  using FloatLeaf = openvdb::FloatTree::LeafNodeType;
  using IndexLeaf = Int32Tree::LeafNodeType;
  std::vector<FloatLeaf*> dleaves;
  dist.getNodes(dleaves);
  std::vector<IndexLeaf*> ileaves(dleaves.size());
  std::unordered_map<openvdb::Coord, std::size_t> leaf_of;
  for (std::size_t i = 0; i < dleaves.size(); ++i) {
    ileaves[i] = index.probeLeaf(dleaves[i]->origin());
    leaf_of.emplace(dleaves[i]->origin(), i);
  }
  std::vector<char> todo(dleaves.size(), 1);
  VoxelMasks visit(dleaves.size());
  for (std::size_t i = 0; i < dleaves.size(); ++i) visit[i] = dleaves[i]->getValueMask();  // the first sweep: every voxel
  IndexUpdates updates(dleaves.size());
  int sweeps = 0;
  for (; sweeps < max_sweeps; ++sweeps) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dleaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
      openvdb::tree::ValueAccessor<const Int32Tree, false> acc(index);
      std::vector<openvdb::Int32> cand;
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        updates[i].clear();
        if (!todo[i] || !ileaves[i]) continue;
        for (auto it = visit[i].beginOn(); it; ++it) {
          const openvdb::Index off = it.pos();
          if (!dleaves[i]->isValueOn(off)) continue;
          const openvdb::Coord ijk = dleaves[i]->offsetToGlobalCoord(off);
          const Eigen::Vector3d p(ijk.x(), ijk.y(), ijk.z());
          const openvdb::Int32 start = ileaves[i]->getValue(off);
          openvdb::Int32 best = start;
          double best_d2 = (best >= 0 && best < ntri) ? dist2(p, static_cast<std::size_t>(best)) : std::numeric_limits<double>::infinity();
          cand.clear();
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) {
                openvdb::Int32 k;
                if (!acc.probeValue(ijk.offsetBy(dx, dy, dz), k) || k < 0 || k >= ntri || k == start) continue;
                if (std::find(cand.begin(), cand.end(), k) != cand.end()) continue;
                cand.push_back(k);
                const double d2 = dist2(p, static_cast<std::size_t>(k));
                if (d2 < best_d2 * (1 - 1e-12)) best_d2 = d2, best = k;
              }
          if (best != start) updates[i].emplace_back(off, best);
        }
      }
    });
    if (!apply_sweep(ileaves, updates, leaf_of, todo, visit)) break;
  }
  return sweeps;
}

// Calls f(value_iterator, k, ijk) for every active voxel of `dist` whose closest triangle in
// `index` is a triangle (0 <= k < ntri), its leaves in parallel; f may set the voxel's value.
// The one loop over the band that the distance field, the shell band and the thin-feature
// shift all make.
template <class F>
void for_each_closest_voxel(openvdb::FloatTree& dist, const Int32Tree& index, openvdb::Int32 ntri, F&& f) {
  std::vector<openvdb::FloatTree::LeafNodeType*> dleaves;
  dist.getNodes(dleaves);
  std::vector<const Int32Tree::LeafNodeType*> ileaves(dleaves.size());
  for (std::size_t i = 0; i < dleaves.size(); ++i) ileaves[i] = index.probeConstLeaf(dleaves[i]->origin());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dleaves.size()), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!ileaves[i]) continue;
      for (auto it = dleaves[i]->beginValueOn(); it; ++it) {
        const openvdb::Int32 k = ileaves[i]->getValue(it.pos());
        if (k < 0 || k >= ntri) continue;
        f(it, k, it.getCoord());
      }
    }
  });
}

}  // namespace zomefab::detail
