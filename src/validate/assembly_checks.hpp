// The validator's checks of assembly.json (private to src/validate): pegs in free holes of the
// right shape at the right depth, parallel per piece, and the order replayed by sweeping every
// piece in against the frame and the pieces already on (a subassembly's pieces first joined to
// each other, then pushed on together).
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct ListedPeg {
  int ball = -1, hole = -1;
  std::string color;
  double length_mm = 0, root_mm = 0;
};

struct ListedPiece {
  std::string name;
  std::string problem;  // what the builder said it could not do for this piece
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  std::vector<ListedPeg> pegs;
  // assembly.json "neighbours" (what a piece without pegs is glued to); absent in folders of
  // before 2026-12-21: nullopt.
  std::optional<std::vector<std::string>> neighbours;
};

// Pieces glued together before they go on (assembly.json "subassemblies"): pieces[k] (k >= 1)
// slides onto those before it coming in along join_direction[k - 1].
struct ListedSubassembly {
  std::vector<std::string> pieces;
  std::vector<Eigen::Vector3d> join_direction;
};

struct ListedAssembly {
  std::vector<std::string> order;
  std::vector<ListedSubassembly> subassemblies;
  std::vector<std::string> unplaced;  // declared: pieces no order could place
  // The unplaced pieces in the steps they still go on in (AssemblyOrder::unplaced_steps); empty
  // in a folder written before there were steps.
  std::vector<std::vector<std::string>> unplaced_steps;
  std::map<std::string, ListedPiece> pieces;
  double clearance_mm = 0, nub_length_mm = 0, chamfer_mm = 0;
};

// DIR/assembly.json, read; an error when it is missing or malformed.
Result<ListedAssembly> read_assembly(const std::filesystem::path& dir);

// A piece as the validator read it: model millimetres, null when it could not be read.
struct AssembledPiece {
  std::string name;
  const TriangleMesh* mesh = nullptr;
};

struct AssemblyCheckCounts {
  int pegs = 0;
  int sweeps = 0;  // (piece, obstacle) pairs swept
};

// Every check of the file against the frame and the pieces; problems go to `add(kind, text)`.
// What the file itself declares it could not do (pieces in "unplaced", pieces without pegs that
// say why) is not a fault of the folder: it goes to `warn`.
AssemblyCheckCounts check_assembly(const Frame& frame, const ListedAssembly& assembly, const std::vector<AssembledPiece>& pieces,
                                   const std::function<void(const std::string&, const std::string&)>& add,
                                   const std::function<void(const std::string&)>& warn);

}  // namespace zomefab
