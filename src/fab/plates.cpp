// Packing pieces onto plates (plates.hpp): MaxRects (Jylänki, "A thousand ways to pack the bin",
// 2010) with the best-short-side-fit rule, each rectangle grown by the spacing so that placed
// pieces keep it between them.
#include "zomefab/plates.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numeric>

namespace zomefab {

namespace {

struct Rect {
  double x, y, w, h;
};

bool contains(const Rect& a, const Rect& b) {
  return b.x >= a.x - 1e-9 && b.y >= a.y - 1e-9 && b.x + b.w <= a.x + a.w + 1e-9 && b.y + b.h <= a.y + a.h + 1e-9;
}

class MaxRects {
 public:
  MaxRects(double w, double h) { free_.push_back({0, 0, w, h}); }

  // The best place for a w × h rectangle (either way round), or false.
  bool find(double w, double h, Rect& where, bool& turned) const {
    double best_short = std::numeric_limits<double>::max(), best_long = best_short;
    bool found = false;
    for (const Rect& f : free_)
      for (int t = 0; t < 2; ++t) {
        const double rw = t ? h : w, rh = t ? w : h;
        if (rw > f.w + 1e-9 || rh > f.h + 1e-9) continue;
        const double s = std::min(f.w - rw, f.h - rh), l = std::max(f.w - rw, f.h - rh);
        if (s < best_short - 1e-9 || (s < best_short + 1e-9 && l < best_long)) {
          best_short = s;
          best_long = l;
          where = {f.x, f.y, rw, rh};
          turned = t == 1;
          found = true;
        }
      }
    return found;
  }

  void place(const Rect& r) {
    std::vector<Rect> next;
    for (const Rect& f : free_) {
      if (r.x >= f.x + f.w || r.x + r.w <= f.x || r.y >= f.y + f.h || r.y + r.h <= f.y) {
        next.push_back(f);
        continue;
      }
      if (r.x > f.x) next.push_back({f.x, f.y, r.x - f.x, f.h});
      if (r.x + r.w < f.x + f.w) next.push_back({r.x + r.w, f.y, f.x + f.w - r.x - r.w, f.h});
      if (r.y > f.y) next.push_back({f.x, f.y, f.w, r.y - f.y});
      if (r.y + r.h < f.y + f.h) next.push_back({f.x, r.y + r.h, f.w, f.y + f.h - r.y - r.h});
    }
    free_.clear();
    for (std::size_t i = 0; i < next.size(); ++i) {
      bool inside = false;
      for (std::size_t j = 0; j < next.size() && !inside; ++j)
        inside = i != j && contains(next[j], next[i]) && (!contains(next[i], next[j]) || j < i);
      if (!inside) free_.push_back(next[i]);
    }
  }

 private:
  std::vector<Rect> free_;
};

}  // namespace

std::vector<Plate> pack_plates(const std::vector<Eigen::Vector2d>& footprints, const Printer& printer, double spacing_mm, double margin_mm) {
  // The usable bed grown by one spacing, every rectangle grown by it too: two placed pieces are
  // then at least one spacing apart and none closer than the margin to an edge.
  const double bed_w = printer.build_mm.x() - 2 * margin_mm + spacing_mm, bed_h = printer.build_mm.y() - 2 * margin_mm + spacing_mm;
  std::vector<int> order(footprints.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return footprints[a].prod() > footprints[b].prod(); });
  std::vector<Plate> plates;
  std::vector<MaxRects> rooms;
  for (int i : order) {
    const double w = footprints[i].x() + spacing_mm, h = footprints[i].y() + spacing_mm;
    Rect where{};
    bool turned = false;
    std::size_t p = 0;
    for (; p < rooms.size(); ++p)
      if (rooms[p].find(w, h, where, turned)) break;
    if (p == rooms.size()) {
      rooms.emplace_back(bed_w, bed_h);
      plates.emplace_back();
      if (!rooms.back().find(w, h, where, turned)) {  // larger than the bed: alone, at the margin
        plates.back().items.push_back({i, margin_mm, margin_mm, false});
        rooms.back() = MaxRects(0, 0);
        continue;
      }
    }
    rooms[p].place(where);
    plates[p].items.push_back({i, margin_mm + where.x, margin_mm + where.y, turned});
  }
  for (auto& plate : plates)
    std::sort(plate.items.begin(), plate.items.end(), [](const PlateItem& a, const PlateItem& b) { return a.piece < b.piece; });
  return plates;
}

TriangleMesh placed_on_plate(const TriangleMesh& printed, const PlateItem& item) {
  TriangleMesh m = printed;
  if (m.vertices.empty()) return m;
  if (item.turned)
    for (auto& v : m.vertices) v = Eigen::Vector3d(-v.y(), v.x(), v.z());
  Eigen::Vector3d lo = m.vertices.front();
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v);
  const Eigen::Vector3d shift(item.x - lo.x(), item.y - lo.y(), -lo.z());
  for (auto& v : m.vertices) v += shift;
  return m;
}

std::string plate_file(int index) { return fmt::format("plates/plate_{:02d}.3mf", index + 1); }

}  // namespace zomefab
