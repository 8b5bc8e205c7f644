// Pieces fused with their pegs, remembered (private to src/connect and the pipeline).
//
// The fusion (an exact CGAL union of a piece and its peg solids) is the order search's dearest
// step: after the sweep tests were cached it took 25 of the 33 % of a build plan_assembly
// takes (max-planck at 400 mm on prusa-mk4). The search fuses the same piece with the same pegs
// again when a change is undone and tried anew, and every plan_assembly after a joining of
// interlocked pieces or a second cut fuses again every piece that did not change. A union is
// named by the piece's triangles (their exact coordinates) and its pegs (every field), so a hit
// is the union the same inputs give.
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "connect/sweep_cache.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// A name for a mesh's content: the same vertices (bit for bit) and triangles give the same name.
std::uint64_t mesh_content_name(const TriangleMesh& mesh);

// One frame and one PegShapeOptions per cache (the build's): they are not part of the name.
// Safe to use from several threads.
class FuseCache {
 public:
  explicit FuseCache(std::size_t max_bytes = std::size_t{512} << 20) : max_bytes_(max_bytes) {}
  // The union of the piece named `piece` with `pegs`, if it was made.
  std::optional<Result<TriangleMesh>> find(std::uint64_t piece, const std::vector<Peg>& pegs) const;
  void store(std::uint64_t piece, const std::vector<Peg>& pegs, const Result<TriangleMesh>& fused);
  std::size_t hits() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return hits_;
  }
  std::size_t misses() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return misses_;
  }

 private:
  static std::string key(std::uint64_t piece, const std::vector<Peg>& pegs);
  std::size_t max_bytes_, bytes_ = 0;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Result<TriangleMesh>> unions_;
  std::deque<std::string> age_;  // oldest first: dropped first when over max_bytes
  mutable std::size_t hits_ = 0, misses_ = 0;
};

// plan_assembly (connect.hpp) with the unions kept in `cache` and the sweep tests in `sweeps`
// across calls on the same frame and options (the build's first plan, its second cut and its
// joinings).
Result<AssemblyPlan> plan_assembly(const Frame& frame, const std::vector<TriangleMesh>& pieces, const Eigen::Vector3d& up,
                                   const ConnectOptions& options, int max_direction_changes,
                                   const std::function<void(std::string_view, double)>& progress,
                                   const std::vector<int>& preferred_direction, const std::vector<int>& rank, FuseCache& cache,
                                   SweepTestCache& sweeps);

}  // namespace zomefab
