// Frame optimization by simulated annealing (paper §3.3): Metropolis-Hastings over local moves on
// exact lattice positions, geometric cooling, incremental energy. Every proposal that would
// leave the free region, collide, reuse a hole, exceed the part budget or disconnect the frame is
// rejected before it is scored, so the frame is valid after every step.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/energy.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/progress.hpp"
#include "zomefab/status.hpp"
#include "zomefab/surface_samples.hpp"

namespace zomefab {

enum class MoveKind : int {
  kSplit = 0,  // a new ball beside a strut, joined to both its ends (paper: split)
  kMerge,      // a strut between two neighbours of a ball (paper: merge)
  kBridge,     // a strut between two balls whose difference is a strut vector (paper: bridge)
  kKill,       // remove a ball and its struts (paper: kill)
  kGrow,       // a new ball one strut from a ball, joined to every ball one strut from it
  kUnlink,     // remove one strut
  kCount
};
inline constexpr int kMoveKinds = static_cast<int>(MoveKind::kCount);
const char* move_name(MoveKind k);

// Caps on how many of each part the frame may use (a kit the user owns). Absent = unlimited.
struct Inventory {
  std::optional<int> balls;
  std::map<std::string, int> struts;  // part name -> count; a part not listed is unavailable
  bool limits_struts = false;         // false: struts unlimited
};
// "basic", "creator1", "basic:3" (three kits), or a file: CSV "part,count" lines or JSON {"B0": 30, ...}
// ("ball" for balls). Errors name the line at fault.
Result<Inventory> parse_inventory(const std::string& spec);
// Is this frame within the inventory? Lists what is over.
std::vector<std::string> inventory_excess(const Frame& frame, const Inventory& inventory);

struct AnnealOptions {
  double t_init = 1.0;
  double cooling = 0.99;       // T ← cooling·T ...
  // ... every this many proposals. The paper cooled every 100 (68,800 proposals to t_end);
  // ten times slower cooling costs ~3 s here and lowers the energy markedly (docs/design.md).
  int cooling_every = 1000;
  double t_end = 1e-3;         // stop when T < t_end (688,000 proposals with the defaults)
  std::uint64_t seed = 1;
  std::array<double, kMoveKinds> move_weights = {1, 1, 1, 1, 1, 1};
  CatalogueOptions parts;      // which struts moves may add
  Inventory inventory;
  EnergyOptions energy;
};

struct MoveStats {
  std::int64_t proposed = 0, invalid = 0, accepted = 0;
};

struct AnnealResult {
  Frame frame;
  EnergyTerms before, after;  // the initial frame, and the returned (best seen) frame
  double final_energy = 0;     // where the walk ended (>= the best)
  double after_best = 0;       // the best total seen (= after.total)
  std::int64_t proposals = 0;
  std::array<MoveStats, kMoveKinds> moves{};
  double seconds = 0;
  double n_target = 0;
  double final_temperature = 0;
};

// The schedule's values: t_init and t_end finite and > 0, 0 < cooling < 1, cooling_every >= 1
// (anneal_frame refuses others; callers that derive the schedule's length check first).
Status check_schedule(const AnnealOptions& options);

Result<AnnealResult> anneal_frame(const Frame& initial, const FreeRegion& region, const SurfaceSamples& samples,
                                  const AnnealOptions& options, const ProgressFn& progress = {});

}  // namespace zomefab
