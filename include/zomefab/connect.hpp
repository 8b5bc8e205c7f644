// Connectors and assembly (paper §5.2 and what it left out): every shell piece gets printed
// pegs that plug into free holes of frame balls, all parallel so the piece goes on in one push,
// and the pieces get an order in which each one slides on along its pegs without touching the
// frame or a piece already placed. src/connect/ holds the implementation: peg_placement.cpp
// (directions and pegs), sweep.cpp (the swept-motion tests), assembly_order.cpp (the order).
#pragma once
#include <algorithm>
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/peg.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct ConnectOptions {
  PegShapeOptions shape;
  // Longest peg, mouth of the hole to the shell's inner surface, mm. A printed shaft of a
  // strut's section (5.46 × 3.38 mm blue) is stiff to about ten times its width.
  double max_length_mm = 60.0;
  int max_pegs_per_piece = 4;
  // Pegs of one piece at least this far apart (landing points), so they hold against turning.
  double min_spacing_mm = 25.0;
  // Shell left between a peg's root and the outer surface, measured along the surface normal.
  double min_wall_mm = 0.8;
  // Largest angle between a peg and the inner surface's inward normal where it lands: a peg
  // meeting the shell at a grazing angle leaves a boss half outside the piece.
  double max_landing_angle_deg = 60.0;
  // Gap a peg keeps from every frame part it does not plug into and from other pegs, mm.
  double frame_clearance_mm = 0.5;
  // Piece vertices used per direction when directions are compared (all are used for the
  // final check): enough that no frame part (radius >= 2.9 mm) slips between them.
  int sweep_samples = 6000;
};

struct Peg {
  int ball = -1, hole = -1;
  Color color = Color::kBlue;
  double root_mm = 0;    // ball centre to the boss's last ring (its lowest corner), along the axis
  // Each corner of the boss's last ring raised to sink_mm into the shell along its own line
  // (a tilted inner surface), ball centre to corner along the axis, in hole_outline's order.
  std::vector<double> boss_top_mm;
  double length_mm = 0;  // hole mouth to the shell's inner surface along the axis
  double landing_angle_deg = 0;  // between the axis and the inner surface's inward normal
  Eigen::Vector3d landing_mm = Eigen::Vector3d::Zero();  // where the axis meets the inner surface
};

// The directions a piece may come in along, by index: the 62 holes' first (a piece with pegs
// comes in along its pegs' hole), then kFineDirections more, spread evenly over the sphere
// (Fibonacci points, model frame), for pieces without pegs: a glued piece is not bound to a hole,
// and some pass the frame only within a few degrees (homer at 400 mm: two pieces free of the
// frame along 3 of 4,000 directions and none of the 62).
inline constexpr int kFineDirections = 4000;
inline constexpr int kPushDirections = kHoleCount + kFineDirections;
inline constexpr int kFineAlternatives = 8;
// Unit, model frame, from the ball out (as PieceConnectors::direction); index in [0, kPushDirections).
Eigen::Vector3d push_direction(const Frame& frame, int index);

struct PieceConnectors {
  // The way it comes in, an index of push_direction: below kHoleCount the hole every peg of the
  // piece uses (one direction); above, a finer direction a piece without pegs may take; -1 none.
  int direction_index = -1;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, model frame: from the ball out
  std::vector<Peg> pegs;
  // Directions (push_direction indices) that had at least one valid peg and a sweep free of the
  // frame, best first (the order search falls back on them); for a piece without pegs, the
  // directions it passes the frame along.
  std::vector<int> alternatives;
  std::string problem;              // empty, or why the piece has fewer than two pegs / none
};

// Chooses every piece's direction among the 62 holes and its pegs. `pieces` are the cut
// solids as assembled (closed, outward, model mm). For each direction: candidate pegs are the
// free holes of that direction (no strut, no peg of an earlier piece) whose axis first meets
// this piece's inner surface (no other piece in between) within max_length, at an angle within
// max_landing_angle, with the boss landing on the piece and leaving min_wall of shell; the
// peg's capsules are clear of every frame part but its own ball and that ball's struts, and of
// the pegs already placed; and the piece, moved out along the direction, meets no frame part.
// The direction with the most pegs (up to max_pegs_per_piece, spread at least min_spacing
// apart, farthest-point order) wins, then the widest spread, then the shortest mean shaft.
// Pieces are served largest first; a piece gets a problem line when it has fewer than two.
Result<std::vector<PieceConnectors>> place_pegs(const Frame& frame, const std::vector<TriangleMesh>& pieces,
                                                const ConnectOptions& options = {});

// place_pegs in steps, for the order search that changes a piece's direction: the candidates
// of every (piece, direction) are found once (the rays, the frame tests, the sweeps), then
// chosen from as often as needed. The pieces and frame must outlive it.
class PegPlanner {
 public:
  PegPlanner(const Frame& frame, const std::vector<TriangleMesh>& pieces, const ConnectOptions& options = {});
  ~PegPlanner();
  PegPlanner(const PegPlanner&) = delete;
  PegPlanner& operator=(const PegPlanner&) = delete;
  std::vector<PieceConnectors> place_all() const;  // what place_pegs returns
  // Piece `piece`'s pegs chosen anew in `direction_hole`, every other piece keeping its pegs in
  // `current`; nullopt when no peg fits that way or the piece cannot come in along it.
  std::optional<PieceConnectors> repick(int piece, int direction_hole, const std::vector<PieceConnectors>& current) const;
  // For a piece no peg fits (or whose pegs did not join it): no pegs, and a direction it can come
  // in along without touching the frame, the one nearest to the line from the nearest ball to
  // the piece's centre first; `alternatives` holds every such direction of the 62 holes. When
  // the frame is in the way of all 62, the kFineDirections are tried, and up to
  // kFineAlternatives of those it passes along, spread apart, are kept. Direction zero (and no
  // alternatives) when none passes.
  PieceConnectors glue_only(int piece) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The peg solids of one piece, model mm (peg_mesh for each peg).
std::vector<TriangleMesh> peg_solids(const Frame& frame, const PieceConnectors& connectors, const PegShapeOptions& shape);

// Whether `moving`, coming in from far along +dir to where it is, passes through `still`:
// rays from every vertex of `moving` along +dir against `still`, and from every vertex of
// `still` along -dir against `moving` (pieces' vertices are at most a voxel apart, so a
// collision deeper than that cannot hide between them). Counts the blocking rays.
struct SweepHit {
  std::size_t rays = 0;    // rays that hit
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  // one vertex whose ray hits
  // The shortest blocking ray: how far out from the seat the pieces first meet.
  double nearest_mm = std::numeric_limits<double>::infinity();
};
SweepHit sweep_blocked(const TriangleMesh& moving, const Eigen::Vector3d& dir, const TriangleMesh& still);

// The frame parts a piece moving in along +dir would touch (ball and strut indices as in
// `frame`; struts offset by balls.size()). The balls its pegs plug into and their struts are
// not obstacles within 15 mm of such a ball's centre (where the peg's nub and shaft start),
// only farther out. `stride` > 1 tests every stride-th vertex only.
std::vector<int> sweep_frame_hits(const Frame& frame, const TriangleMesh& moving, const Eigen::Vector3d& dir,
                                  const std::vector<int>& own_balls, double clearance_mm, int stride = 1);

// Pieces glued together off the frame and pushed on as one (their pegs all parallel): pieces[0]
// first, then each pieces[k] slid onto those before it in the list, coming in along
// join_direction[k - 1] (unit, from outside, as a piece's direction). For pieces that, each
// along its own direction, stand in each other's way on the frame.
struct Subassembly {
  std::vector<int> pieces;
  std::vector<Eigen::Vector3d> join_direction;
};

struct AssemblyOrder {
  std::vector<int> order;  // piece indices in the order they go on (all pieces when complete)
  // Members of a subassembly stand together in `order`, in the subassembly's own order.
  std::vector<Subassembly> subassemblies;
  // Pairs (a, b): a must go on before b (b, seated, stands in a's way).
  std::vector<std::pair<int, int>> before;
  std::vector<int> unplaced;  // pieces no order could place (a cycle or a frame collision)
  // The unplaced pieces again, in steps that still go on in sequence after `order`: a step is
  // one piece, or the pieces of one cycle of the blocking relation (they stand in each other's
  // way, so they go on together, eased past each other). Every piece of a step passes the frame
  // and every piece of `order` and of the steps before it; only a step's own pieces block each
  // other. (The strongly connected components of what is left, in a topological order of them.)
  std::vector<std::vector<int>> unplaced_steps;
  std::vector<std::string> problems;
  bool complete() const { return unplaced.empty(); }
  // Whether unplaced_steps[k] is a cycle: pieces that block each other, rather than one piece or
  // one subassembly (whose pieces go on together anyway).
  bool step_is_cycle(std::size_t k) const {
    const std::vector<int>& st = unplaced_steps[k];
    if (st.size() < 2) return false;
    for (const Subassembly& s : subassemblies)
      if (std::is_permutation(st.begin(), st.end(), s.pieces.begin(), s.pieces.end())) return false;
    return true;
  }
};

// An order in which the pieces (with their pegs, as assembled) go on one at a time, each moving
// in along its direction (`directions[i]`, unit, from outside) without touching a piece already
// placed; the frame is up first. From the pairwise blocking relation (sweep_blocked), a
// topological order; ties go to the piece lowest along `up`, then the lowest index.
AssemblyOrder assembly_order(const std::vector<TriangleMesh>& pieces, const std::vector<Eigen::Vector3d>& directions,
                             const Eigen::Vector3d& up);

// Everything connectors do for a build: pegs placed (PegPlanner), fused with their pieces by an
// exact union (boolean.hpp), the order found. While pieces are left out of the order, the search
// changes one direction at a time: among the unplaced pieces' alternatives, those that leave a
// piece no more unplaced pieces in its way (a sampled sweep) are tried, their pegs chosen anew and
// fused, and a change is kept when the exact order then places more pieces (or as many, with
// fewer blocking pairs among the unplaced); at most max_direction_changes are kept. Sweep tests
// are cached per (piece, direction, other piece) and redone only for pieces that changed.
// A piece no peg fits still gets a direction (PegPlanner::glue_only) and a place in the order:
// it is glued to its neighbours.
struct AssemblyPlan {
  std::vector<PieceConnectors> connectors;  // per piece
  std::vector<TriangleMesh> solids;         // per piece, with its pegs fused in
  AssemblyOrder order;
  int direction_changes = 0;                // kept
  int direction_trials = 0;                 // tried (each an exact order)
  int pegs_dropped = 0;                     // pieces glued instead of pegged to find them a place
  // Left without a place: (p, q) where q stands in p's way along every direction p could take
  // (sampled sweeps of the bare piece): only joining the two into one piece parts them.
  std::vector<std::pair<int, int>> interlocked;
  std::size_t sweep_tests = 0;              // pair tests run (exact and sampled)
  double seconds_place = 0, seconds_fuse = 0, seconds_order = 0, fuse_max_piece_seconds = 0;
};
// `preferred_direction[i]` (a hole index, -1: none) is kept for piece i when a peg fits that way.
// `rank[i]` (when given): among the pieces free to go, the lowest rank goes first (the order a
// leaning cut was made for: PieceCutOptions::label_rank); else the lowest along `up`.
Result<AssemblyPlan> plan_assembly(const Frame& frame, const std::vector<TriangleMesh>& pieces, const Eigen::Vector3d& up,
                                   const ConnectOptions& options = {}, int max_direction_changes = 100,
                                   const std::function<void(std::string_view, double)>& progress = {},
                                   const std::vector<int>& preferred_direction = {}, const std::vector<int>& rank = {});

// Piece labels: the piece's number engraved in its inner face (it faces the frame, unseen once
// assembled), where that face is flattest and farthest from the piece's edges and its pegs.
// Engraved rather than embossed: a groove prints without support whichever way the piece lies.
struct LabelOptions {
  double height_mm = 8.0;   // glyph height (strokes label_stroke_width(height))
  double depth_mm = 0.6;    // groove depth, of a 2.5 mm shell
  // The inner face under the label stays within depth_mm / 3 + 0.15 mm of a plane (the groove
  // keeps at least half its depth everywhere).
  double margin_mm = 2.0;   // from the piece's edges and the pegs' bosses
};
struct LabelPlacement {
  bool placed = false;
  std::string text;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // on the inner face, model mm
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // out of the solid (towards the frame)
  Eigen::Vector3d reading = Eigen::Vector3d::Zero();  // the text's +x
};
// `model` is the distance to the scaled input surface (built once for all pieces) and
// `thickness_mm` the shell's: the inner face is where the piece is that deep. Not placed when no
// spot is flat and wide enough.
LabelPlacement place_label(const TriangleMesh& piece, const SurfaceDistance& model, double thickness_mm, const std::string& text,
                           const PieceConnectors& connectors, const Frame& frame, const LabelOptions& options = {});
// The piece with the label engraved (mesh_difference); the piece unchanged when not placed.
Result<TriangleMesh> engrave_label(const TriangleMesh& piece, const LabelPlacement& label, const LabelOptions& options = {});

}  // namespace zomefab
