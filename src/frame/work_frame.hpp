// The optimizer's mutable frame: a graph of balls and struts on exact lattice positions with
// everything a move needs to be checked and scored quickly: hole occupancy per ball, a position
// map, the collision index, per-ball energy terms, the nearest ball of every surface sample, and
// an undo journal so that a rejected proposal is rolled back exactly.
// Private to the library (and its tests).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <vector>

#include "zomefab/collision.hpp"
#include "zomefab/energy.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/optimize.hpp"
#include "zomefab/surface_samples.hpp"

namespace zomefab::detail {

// xoshiro256** seeded through splitmix64: fast, and the same on every platform (std's
// distributions are not), so a seed gives the same frame everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  std::size_t below(std::size_t n) { return static_cast<std::size_t>((static_cast<unsigned __int128>(next()) * n) >> 64); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_[4];
};

// Every strut a move may add, leaving a ball, in model millimetres too.
struct StrutVector {
  GVec3 v;
  Eigen::Vector3d mm;  // model-space vector (rotation applied)
  int hole;
  int part;            // index into all_parts()
};

class StrutTable {
 public:
  StrutTable(const std::vector<StrutPart>& allowed, const FrameTransform& transform);
  const std::vector<StrutVector>& vectors() const { return vectors_; }
  std::optional<int> find(const GVec3& v) const;
  // Pairs (j, k) with v_j + v_k = v_i and neither parallel to v_i: the two struts of a split.
  const std::vector<std::pair<int, int>>& splits(int i) const { return splits_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<StrutVector> vectors_;
  std::unordered_map<GVec3, int, GVec3Hash> index_;
  std::vector<std::vector<std::pair<int, int>>> splits_;
};

// A proposed change. New balls are referred to as -1 - (index into new_balls).
struct Change {
  MoveKind kind = MoveKind::kSplit;
  std::vector<GVec3> new_balls;
  struct NewStrut {
    int a, b;       // ball ids, or -1 - i for new_balls[i]
    int table;      // StrutTable index of the vector from a to b
  };
  std::vector<NewStrut> new_struts;
  std::vector<int> remove_struts;
  std::vector<int> remove_balls;  // their struts must be in remove_struts
};

class WorkFrame {
 public:
  static constexpr double kInventoryPenalty = 1000.0;  // per part over the inventory
  static constexpr int kStrutIdBase = 1 << 26;  // collision-index ids of struts

  WorkFrame(const Frame& initial, const FreeRegion& region, const SurfaceSamples& samples, const AnnealOptions& options);

  // Checks a change without modifying anything: free region, collisions, holes, inventory,
  // connectivity. Returns false if it must be rejected.
  bool valid(Change& c);  // may add the optional struts of a grow move
  // Applies a valid change, journaled; then commit() keeps it or rollback() undoes it exactly.
  void apply(const Change& c);
  void commit();
  void rollback();

  EnergyTerms energy() const;   // from the running sums
  double total_energy() const { return energy().total; }
  Frame to_frame() const;       // compacted: balls and struts renumbered in a canonical order

  // Random choices for proposals.
  std::size_t ball_count() const { return alive_balls_.size(); }
  std::size_t strut_count() const { return alive_struts_.size(); }
  int random_ball(Rng& rng) const { return alive_balls_[rng.below(alive_balls_.size())]; }
  int random_strut(Rng& rng) const { return alive_struts_[rng.below(alive_struts_.size())]; }

  // Proposal builders (return nullopt when the move does not apply here).
  std::optional<Change> propose(MoveKind kind, Rng& rng);

  const StrutTable& table() const { return table_; }
  double n_target() const { return n_target_; }

  // For tests: full invariants (graph, holes, index, sums) against a recomputation; empty if fine.
  std::vector<std::string> check_invariants() const;

 private:
  struct BallRec {
    GVec3 pos;
    Eigen::Vector3d mm;
    std::uint64_t holes = 0;  // bit h set: hole h holds a strut
    std::vector<int> struts;
    bool alive = false;
    double reg = 0, val = 0, node = 0;  // per-ball energy terms
  };
  struct StrutRec {
    int a = -1, b = -1, hole_a = -1, hole_b = -1, part = -1;
    bool alive = false;
  };
  struct Cell {
    Eigen::Vector3d lo, hi;
    std::vector<int> samples;
    double dmax = 0;  // an upper bound of the nearest-ball distance of its samples
  };
  enum class OpKind { kAddBall, kRemoveBall, kAddStrut, kRemoveStrut, kSample };
  struct Op {
    OpKind kind;
    int id;
    int old_owner = -1;
    double old_d = 0, old_cost = 0;
  };
  struct Sums {
    double dist = 0, node = 0, reg = 0, val = 0;
    std::int64_t balls = 0, struts = 0;
  };

  int add_ball(const GVec3& p);
  void remove_ball(int id);
  int add_strut(int a, int b, int table_index);
  void remove_strut(int id);
  void refresh_ball_terms(int id);
  void set_sample(int s, int owner, double d);
  double ball_reg(const BallRec& b) const;
  double node_cost(const Eigen::Vector3d& mm) const;
  bool connected_without(const std::vector<int>& balls, const std::vector<int>& struts, const std::vector<int>& must_reach);
  int part_count(int part) const { return part_counts_[static_cast<std::size_t>(part)]; }

  const FreeRegion& region_;
  const SurfaceSamples& samples_;
  AnnealOptions options_;
  FrameTransform transform_;
  PartGeometry geometry_;
  FreeRegionSpec free_spec_;
  StrutTable table_;
  double n_target_ = 0;
  double L_ = 0;
  std::array<std::array<double, kHoleCount>, kHoleCount> angle_{};

  std::vector<BallRec> balls_;
  std::vector<StrutRec> struts_;
  std::vector<int> alive_balls_, alive_struts_;
  std::vector<int> ball_slot_, strut_slot_;  // index in alive_* (or -1)
  std::unordered_map<GVec3, int, GVec3Hash> at_;
  CollisionIndex index_;
  std::vector<int> part_counts_;

  std::vector<int> owner_, sample_cell_;
  std::vector<double> d_, cost_;
  std::vector<Cell> cells_;
  Sums sums_;

  bool journaling_ = false;
  std::vector<Op> journal_;
  Sums saved_;
  std::vector<int> stamp_;
  int stamp_value_ = 0;
};

}  // namespace zomefab::detail
