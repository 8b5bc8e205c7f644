// The usual way of printing a model too large for the printer, which the estimates compare
// ZomeFab against: the whole model, standing upright, cut by planes into as few parts as fit the
// printer (as PrusaSlicer's cut tool is used), each part printed solid or with sparse infill.
// src/fab/baseline_cut.cpp.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/printer.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

// The model turned so that `up` is the printer's +z (a proper rotation).
TriangleMesh stood_upright(const TriangleMesh& model, Axis up);

// Equal cells along x, y and z of the upright model's box: cells[i] of size cell_mm[i] each,
// the first from `origin`. Every cell fits the printer standing (x and y on the bed, either way
// round, within `margin_mm` of its edges; z under its height less the margin).
struct PlaneCutGrid {
  Eigen::Vector3i cells = Eigen::Vector3i::Ones();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d cell_mm = Eigen::Vector3d::Zero();
  int count() const { return cells.prod(); }
};

// The grid of fewest cells for `box` on `printer` (ties: the smaller largest cell).
PlaneCutGrid plane_cut_grid(const Eigen::AlignedBox3d& box, const Printer& printer, double margin_mm = 2.0);

// The model (closed, outward, upright) within each cell: one closed mesh per cell it reaches
// (a cell may hold several pieces of the model; cells it does not reach are left out). Their
// volumes sum to the model's.
Result<std::vector<TriangleMesh>> cut_by_planes(const TriangleMesh& upright_model, const PlaneCutGrid& grid);

}  // namespace zomefab
