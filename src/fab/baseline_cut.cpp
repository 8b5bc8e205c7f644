// The baseline's plane cuts (baseline.hpp). The cells are exact boxes and each part is the
// model's intersection with one (CGAL corefinement, exact predicates), so the parts' volumes add
// up to the model's; the cells are slightly enlarged at the outside of the grid so that no part
// of the model lies on a box's face.
#include "zomefab/baseline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zomefab/boolean.hpp"

namespace zomefab {

TriangleMesh stood_upright(const TriangleMesh& model, Axis up) {
  TriangleMesh m = model;
  for (auto& v : m.vertices) {
    const Eigen::Vector3d p = v;
    if (up == Axis::kY) v = Eigen::Vector3d(p.x(), -p.z(), p.y());       // +90° about x
    else if (up == Axis::kX) v = Eigen::Vector3d(-p.z(), p.y(), p.x());  // -90° about y
  }
  return m;
}

PlaneCutGrid plane_cut_grid(const Eigen::AlignedBox3d& box, const Printer& printer, double margin_mm) {
  const Eigen::Vector3d size = box.sizes();
  const double bed_a = std::max(1.0, printer.build_mm.x() - 2 * margin_mm);
  const double bed_b = std::max(1.0, printer.build_mm.y() - 2 * margin_mm);
  const double height = std::max(1.0, printer.build_mm.z() - margin_mm);
  const auto cells_along = [](double length, double room) { return std::max(1, static_cast<int>(std::ceil(length / room - 1e-9))); };
  PlaneCutGrid best;
  int best_count = std::numeric_limits<int>::max();
  double best_cell = std::numeric_limits<double>::max();
  // The bed's two sides along the model's x and y, either way round.
  for (const auto& [ax, ay] : {std::pair{bed_a, bed_b}, std::pair{bed_b, bed_a}}) {
    PlaneCutGrid g;
    g.cells = Eigen::Vector3i(cells_along(size.x(), ax), cells_along(size.y(), ay), cells_along(size.z(), height));
    g.origin = box.min();
    g.cell_mm = size.cwiseQuotient(g.cells.cast<double>());
    const double cell = g.cell_mm.maxCoeff();
    if (g.count() < best_count || (g.count() == best_count && cell < best_cell)) {
      best = g;
      best_count = g.count();
      best_cell = cell;
    }
  }
  return best;
}

namespace {

TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

}  // namespace

Result<std::vector<TriangleMesh>> cut_by_planes(const TriangleMesh& upright_model, const PlaneCutGrid& grid) {
  std::vector<TriangleMesh> parts;
  const double pad = 1.0 + grid.cell_mm.maxCoeff();  // beyond the model: the outer faces cut nothing
  for (int k = 0; k < grid.cells.z(); ++k)
    for (int j = 0; j < grid.cells.y(); ++j)
      for (int i = 0; i < grid.cells.x(); ++i) {
        const Eigen::Vector3i c(i, j, k);
        Eigen::Vector3d lo = grid.origin + grid.cell_mm.cwiseProduct(c.cast<double>());
        Eigen::Vector3d hi = lo + grid.cell_mm;
        for (int a = 0; a < 3; ++a) {
          if (c[a] == 0) lo[a] -= pad;
          if (c[a] == grid.cells[a] - 1) hi[a] += pad;
        }
        if (grid.count() == 1) {
          parts.push_back(upright_model);
          continue;
        }
        auto part = mesh_intersection(upright_model, box_mesh(lo, hi));
        if (!part) return part.error();
        if (!part->triangles.empty()) parts.push_back(std::move(*part));
      }
  return parts;
}

}  // namespace zomefab
