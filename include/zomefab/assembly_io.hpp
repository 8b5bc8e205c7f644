// The assembly files (docs/outputs.md, "Assembly"): assembly.json (the order, every piece's
// direction and pegs, the frame in layers) and assembly.md, the same as steps a person follows.
// Pure functions that return the text; the caller writes it through StagedOutput (io.hpp).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/pieces_io.hpp"

namespace zomefab {

// The frame in build layers: layer 0 is the lowest ball along `up`, layer k the balls one strut
// away from layer k-1 (breadth first). Balls of a kit are identical: the layer and the struts a
// ball holds are how a builder finds the one a peg goes into.
std::vector<int> frame_layers(const Frame& frame, const Eigen::Vector3d& up);

struct AssemblyDoc {
  const Frame* frame = nullptr;
  const std::vector<PrintedPiece>* pieces = nullptr;  // with connectors
  const AssemblyOrder* order = nullptr;
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  PegShapeOptions peg_shape;
  std::string model_name;
};

// What to do with a piece without pegs, given its neighbours (PrintedPiece::neighbours; none: a
// separate part of the model, whole in the piece): "glue it to piece_03 and piece_07".
std::string glue_advice(const std::vector<std::string>& neighbours);

nlohmann::json assembly_json(const AssemblyDoc& doc);
std::string assembly_markdown(const AssemblyDoc& doc);
// views/piece_NN.svg: the frame seen from where piece `index` comes in (looking along its push,
// the model's up upwards), the balls its pegs go into ringed and numbered as in assembly.md,
// the piece's outline over them (src/io/assembly_view.cpp).
std::string piece_view_svg(const AssemblyDoc& doc, int index);

}  // namespace zomefab
