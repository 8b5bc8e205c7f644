// The validator's replay of assembly.json (src/validate/assembly_checks.hpp) on pieces whose
// answer is known: two plates that stand in each other's way.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "shapes.hpp"
#include "validate/assembly_checks.hpp"
#include "zomefab/assembly_io.hpp"

namespace zomefab {
namespace {

using test::make_box;

// Pieces without pegs (glued, as the builder says) keep the peg checks out of it.
// a comes in from +z under b; b comes in from -z over a: each needs the other gone. c, off to
// the side, comes in from +z and meets neither.
struct Blocked {
  TriangleMesh a = make_box({0, 0, 0}, {10, 10, 2}), b = make_box({5, 0, 10}, {15, 10, 12}), c = make_box({40, 0, 0}, {50, 10, 2});
  ListedAssembly listed;
  Blocked() {
    listed.pieces["a"] = {"a", "no peg fits: glued", Eigen::Vector3d::UnitZ(), {}};
    listed.pieces["b"] = {"b", "no peg fits: glued", -Eigen::Vector3d::UnitZ(), {}};
    listed.pieces["c"] = {"c", "no peg fits: glued", Eigen::Vector3d::UnitZ(), {}};
    listed.order = {"c"};
    listed.unplaced = {"a", "b"};
  }
  mutable std::vector<std::string> warnings;
  std::vector<std::string> problems() const {
    std::vector<std::string> out;
    warnings.clear();
    const std::vector<AssembledPiece> pieces{{"a", &a}, {"b", &b}, {"c", &c}};
    check_assembly(Frame{}, listed, pieces, [&](const std::string& kind, const std::string& text) { out.push_back(kind + ": " + text); },
                   [&](const std::string& text) { warnings.push_back(text); });
    return out;
  }
};

bool mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const std::string& p : problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

TEST(AssemblyChecks, PiecesThatBlockEachOtherPassAsOneStepAfterTheOrder) {
  Blocked t;
  t.listed.unplaced_steps = {{"a", "b"}};
  const auto p = t.problems();
  EXPECT_TRUE(p.empty()) << p.front();
  // Said once, for the step (the pieces glued say so too, each).
  EXPECT_TRUE(mentions(t.warnings, "a, b stand in each other's way: they go on together, step 2 of assembly.md"));
  EXPECT_FALSE(mentions(t.warnings, "has no collision-free place"));
  // Without steps (a folder from before them), each unplaced piece is a warning of its own.
  t.listed.unplaced_steps.clear();
  EXPECT_TRUE(t.problems().empty());
  EXPECT_TRUE(mentions(t.warnings, "a has no collision-free place"));
  EXPECT_TRUE(mentions(t.warnings, "b has no collision-free place"));
}

TEST(AssemblyChecks, PiecesThatBlockEachOtherFailAsStepsOfTheirOwn) {
  Blocked t;
  t.listed.unplaced_steps = {{"a"}, {"b"}};
  EXPECT_TRUE(mentions(t.problems(), "b runs into a (placed before it)"));
  t.listed.unplaced_steps = {{"b"}, {"a"}};
  EXPECT_TRUE(mentions(t.problems(), "a runs into b (placed before it)"));
}

TEST(AssemblyChecks, StepsMustHoldEachUnplacedPieceOnce) {
  Blocked t;
  t.listed.unplaced_steps = {{"a"}};
  EXPECT_TRUE(mentions(t.problems(), "b is unplaced but in none of"));
  t.listed.unplaced_steps = {{"a", "b"}, {"a"}};
  EXPECT_TRUE(mentions(t.problems(), "name a twice"));
  t.listed.unplaced_steps = {{"a", "b", "c"}};
  EXPECT_TRUE(mentions(t.problems(), "name c, which is not listed as unplaced"));
}

TEST(AssemblyChecks, APieceWithNoDirectionIsInNoStepAndSaidSo) {
  Blocked t;
  t.listed.pieces["d"] = {"d", "no peg fits: glued", Eigen::Vector3d::Zero(), {}};
  t.listed.unplaced = {"a", "b", "d"};
  t.listed.unplaced_steps = {{"a", "b"}};
  const TriangleMesh d = make_box({80, 0, 0}, {90, 10, 2});
  std::vector<std::string> problems, warnings;
  const std::vector<AssembledPiece> pieces{{"a", &t.a}, {"b", &t.b}, {"c", &t.c}, {"d", &d}};
  const auto run = [&] {
    problems.clear(), warnings.clear();
    check_assembly(Frame{}, t.listed, pieces, [&](const std::string& kind, const std::string& text) { problems.push_back(kind + ": " + text); },
                   [&](const std::string& text) { warnings.push_back(text); });
  };
  run();
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_TRUE(mentions(warnings, "d has no direction free of the frame"));
  // A step cannot hold it: there is no sweep to check.
  t.listed.unplaced_steps = {{"a", "b"}, {"d"}};
  run();
  EXPECT_TRUE(mentions(problems, "name d, which has no direction to come in along"));
}

TEST(AssemblyChecks, AStepIsSweptAgainstTheOrderBeforeIt) {
  // c moved under b: b (in a step after the order) now runs into c as it comes down.
  Blocked t;
  t.c = make_box({8, 0, 4}, {14, 10, 6});
  t.listed.pieces["c"].direction = Eigen::Vector3d::UnitY();  // c itself slides in sideways, clear of a
  t.listed.unplaced_steps = {{"a", "b"}};
  EXPECT_TRUE(mentions(t.problems(), "b runs into c (placed before it)"));
}

TEST(AssemblyChecks, APieceWithoutPegsIsToldWhatToGlueItTo) {
  Blocked t;
  t.listed.unplaced_steps = {{"a", "b"}};
  // A folder from before the neighbours were listed: the words of then.
  EXPECT_TRUE(t.problems().empty());
  EXPECT_TRUE(mentions(t.warnings, "a has no peg (no peg fits: glued): glue it to its neighbours"));
  t.listed.pieces["a"].neighbours = std::vector<std::string>{"b", "c"};
  t.listed.pieces["b"].neighbours = std::vector<std::string>{"a"};
  t.listed.pieces["c"].neighbours = std::vector<std::string>{};
  EXPECT_TRUE(t.problems().empty());
  EXPECT_TRUE(mentions(t.warnings, "a has no peg (no peg fits: glued): glue it to its neighbours (b and c)"));
  EXPECT_TRUE(mentions(t.warnings, "b has no peg (no peg fits: glued): glue it to its neighbours (a)"));
  EXPECT_TRUE(mentions(t.warnings, "c has no peg (no peg fits: glued): it is a separate part of the model, whole in this piece"));
  // Names that are not pieces, or the piece itself, are the file's fault.
  t.listed.pieces["c"].neighbours = std::vector<std::string>{"zz", "c"};
  EXPECT_TRUE(mentions(t.problems(), "c names zz as a neighbour, which is not listed"));
  EXPECT_TRUE(mentions(t.problems(), "c names c as a neighbour, itself"));
}

TEST(AssemblyText, GlueAdviceNamesTheNeighbours) {
  EXPECT_EQ(glue_advice({"piece_03"}), "glue it to its neighbours (piece_03)");
  EXPECT_EQ(glue_advice({"piece_03", "piece_07", "piece_11"}), "glue it to its neighbours (piece_03, piece_07 and piece_11)");
  EXPECT_EQ(glue_advice({}).rfind("it is a separate part of the model", 0), 0u);
}

}  // namespace
}  // namespace zomefab
