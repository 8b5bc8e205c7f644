// Sweep-test results remembered across order searches (private to src/connect and the pipeline).
//
// A test sweeps one solid along a hole's direction against another (sweep_blocked): its result
// is a function of the two solids' contents, the direction and whether every vertex casts a ray
// (or a sample of them, whose stride also follows from the two contents). Every plan_assembly
// after a joining of interlocked pieces or a second cut sweeps again most pairs of pieces that
// did not change (max-planck at 400 mm: 13 of its 18 pieces came out of the joined cut as they
// were, and the second search took as long as the first, 19 s). Kept here by those names, the
// second search runs only the tests of pieces that changed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>

namespace zomefab {

// A test by what it sweeps: the moving solid's content name (mesh_content_name), the still
// solid's, the direction (a hole index of the build's frame) and whether it is exact.
struct SweepTestKey {
  std::uint64_t moving = 0, still = 0;
  int dir = -1;
  bool exact = false;
  bool operator==(const SweepTestKey& o) const { return moving == o.moving && still == o.still && dir == o.dir && exact == o.exact; }
};

// One frame and one ConnectOptions::sweep_samples per cache (the build's): they are not part of
// the key. Not for concurrent writers (the search stores after its parallel sweeps).
class SweepTestCache {
 public:
  std::optional<bool> find(const SweepTestKey& k) const {
    const auto it = results_.find(k);
    if (it == results_.end()) return std::nullopt;
    return it->second != 0;
  }
  void store(const SweepTestKey& k, bool blocked) { results_[k] = blocked ? 1 : 0; }
  std::size_t size() const { return results_.size(); }

 private:
  struct Hash {
    std::size_t operator()(const SweepTestKey& k) const {
      return static_cast<std::size_t>(k.moving * 0x9E3779B97F4A7C15ull ^ (k.still + 0x632BE59BD9B4E019ull + (k.moving << 6)) ^
                                      (static_cast<std::uint64_t>(k.dir) << 1 | static_cast<std::uint64_t>(k.exact)));
    }
  };
  std::unordered_map<SweepTestKey, char, Hash> results_;
};

}  // namespace zomefab
