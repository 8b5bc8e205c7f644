// Piece labels (connect.hpp): where on the inner face, and the engraving.
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "zomefab/boolean.hpp"
#include "zomefab/connect.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/label_text.hpp"

namespace zomefab {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A hash grid of points for radius queries.
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}
  void add(const Eigen::Vector3d& p, int id) { cells_[key(p)].push_back({p, id}); }
  template <class F>
  void near(const Eigen::Vector3d& p, double r, F&& f) const {
    const int k = static_cast<int>(std::ceil(r / cell_));
    const auto c = cell(p);
    for (int i = -k; i <= k; ++i)
      for (int j = -k; j <= k; ++j)
        for (int l = -k; l <= k; ++l) {
          const auto it = cells_.find(pack(c[0] + i, c[1] + j, c[2] + l));
          if (it == cells_.end()) continue;
          for (const auto& [q, id] : it->second)
            if ((q - p).squaredNorm() <= r * r) f(q, id);
        }
  }

 private:
  std::array<long long, 3> cell(const Eigen::Vector3d& p) const {
    return {static_cast<long long>(std::floor(p.x() / cell_)), static_cast<long long>(std::floor(p.y() / cell_)),
            static_cast<long long>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t pack(long long i, long long j, long long k) {
    return (static_cast<std::uint64_t>(i & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(j & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(k & 0x1FFFFF);
  }
  std::uint64_t key(const Eigen::Vector3d& p) const {
    const auto c = cell(p);
    return pack(c[0], c[1], c[2]);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<Eigen::Vector3d, int>>> cells_;
};

}  // namespace

LabelPlacement place_label(const TriangleMesh& piece, const SurfaceDistance& sd, double thickness, const std::string& text,
                           const PieceConnectors& pc, const Frame& frame, const LabelOptions& o) {
  LabelPlacement out;
  out.text = text;
  const double width = text_width(text, o.height_mm);
  const double reach = 0.5 * std::hypot(width, o.height_mm) + o.margin_mm;  // the label's disc
  const std::size_t nt = piece.triangles.size();
  std::vector<Eigen::Vector3d> centroid(nt), normal(nt);
  std::vector<char> inner(nt, 0);
  tbb::parallel_for(std::size_t{0}, nt, [&](std::size_t t) {
    const auto& tri = piece.triangles[t];
    const Eigen::Vector3d a = piece.vertices[static_cast<std::size_t>(tri[0])], b = piece.vertices[static_cast<std::size_t>(tri[1])],
                          c = piece.vertices[static_cast<std::size_t>(tri[2])];
    centroid[t] = (a + b + c) / 3;
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() <= 0) return;
    normal[t] = n.normalized();
    // The inner face: a shell thickness deep, facing away from the surface.
    // (By depth alone: the mesher's triangles are voxel-sized and their normals noisy.)
    const double d = sd.unsigned_distance(centroid[t]);
    inner[t] = std::abs(d - thickness) <= 0.35 && sd.inside(centroid[t]) ? 1 : d < 0.35 ? 2 : 0;  // 2: the outer face
  });
  // The edges are asked for the nearest within 3 reaches: a cell of a reach keeps that to 7³
  // cells (4 mm cells were 19³ lookups a candidate, most of the engraving's time at 2 m); the
  // nearest is the same whatever the cells. The face's disc (summed in cell order) keeps 4 mm.
  PointGrid edges(std::max(4.0, reach)), face(4.0);
  // The label keeps away from the cut faces and the pegs (neither inner nor outer face).
  for (std::size_t t = 0; t < nt; ++t)
    if (inner[t] == 1)
      face.add(centroid[t], static_cast<int>(t));
    else if (inner[t] == 0)
      edges.add(centroid[t], static_cast<int>(t));
  std::vector<Eigen::Vector3d> bosses;
  for (const Peg& g : pc.pegs) bosses.push_back(g.landing_mm);
  const double boss_reach = peg_boss_radius(Color::kBlue) + 1.0;  // the widest boss
  // Candidates: inner-face triangles, best clearance from the edges first.
  double best = -1;
  std::size_t step = std::max<std::size_t>(1, nt / 4000);
  for (std::size_t t = 0; t < nt; t += step) {
    if (inner[t] != 1) continue;
    const Eigen::Vector3d& p = centroid[t];
    bool ok = true;
    for (const auto& q : bosses) ok = ok && (q - p).norm() > reach + boss_reach;
    if (!ok) continue;
    double clear = std::numeric_limits<double>::infinity();
    edges.near(p, 3 * reach, [&](const Eigen::Vector3d& q, int) { clear = std::min(clear, (q - p).norm()); });
    if (clear < reach || clear <= best) continue;
    // Flat enough: the face under the label within a third of the groove's depth of the plane
    // of its area-weighted mean normal, tilted no more than max_tilt from the candidate's spot.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<int> disc;
    face.near(p, reach, [&](const Eigen::Vector3d&, int id) {
      disc.push_back(id);
      const auto& tri = piece.triangles[static_cast<std::size_t>(id)];
      mean += (piece.vertices[static_cast<std::size_t>(tri[1])] - piece.vertices[static_cast<std::size_t>(tri[0])])
                  .cross(piece.vertices[static_cast<std::size_t>(tri[2])] - piece.vertices[static_cast<std::size_t>(tri[0])]);
    });
    if (mean.norm() <= 0) continue;
    mean.normalize();
    bool flat = true;
    for (int id : disc) flat = flat && std::abs((centroid[static_cast<std::size_t>(id)] - p).dot(mean)) <= o.depth_mm / 3 + 0.15;
    if (!flat) continue;
    best = clear;
    out.placed = true;
    out.centre = p;
    out.normal = mean;
  }
  if (!out.placed) return out;
  // Reading along the model's horizontal, as seen from the frame.
  const Eigen::Vector3d up = frame.transform.rotation.col(1);
  Eigen::Vector3d x = up.cross(out.normal);
  if (x.norm() < 0.2) x = Eigen::Vector3d::UnitX().cross(out.normal);
  out.reading = x.normalized();
  return out;
}

Result<TriangleMesh> engrave_label(const TriangleMesh& piece, const LabelPlacement& label, const LabelOptions& o) {
  if (!label.placed) return piece;
  constexpr double kAbove = 2.0;  // the tool stands this far out of the face
  const TriangleMesh strokes = text_mesh(label.text, o.height_mm, o.depth_mm + kAbove);
  const double width = text_width(label.text, o.height_mm);
  const Eigen::Vector3d x = label.reading, z = label.normal, y = z.cross(x);
  // text_mesh's strokes: closed boxes of 8 vertices and 12 triangles each, in order, whose ends
  // overlap where strokes meet. Engraved as a stencil: each stroke shortened at both ends until it
  // meets no other, so the tool is disjoint boxes and one exact difference cuts them all (the
  // union of overlapping strokes came out, after rounding, intersecting itself where it met the
  // piece: on spot at 250 mm, 6 of the first 7 labels placed were refused).
  // A stroke's ends reach half a width past its grid points; a width and 0.2 mm off each end
  // leaves 0.2 mm between strokes that meet. Strokes too short for that (the flag of a 1) go.
  const double gap = label_stroke_width(o.height_mm) + 0.2;
  TriangleMesh tool;
  for (std::size_t b = 0; b * 8 < strokes.vertices.size(); ++b) {
    std::array<Eigen::Vector3d, 8> v;
    for (std::size_t k = 0; k < 8; ++k) v[k] = strokes.vertices[8 * b + k];
    // The long axis in the text's plane: the box's longest horizontal extent.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : v) c += p / 8;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double len = 0;
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = i + 1; j < 8; ++j) {
        Eigen::Vector3d d = v[j] - v[i];
        d.z() = 0;
        if (d.norm() > len) len = d.norm(), axis = d.normalized();
      }
    if (len < 2 * gap + 0.5) continue;
    for (auto& p : v) {
      const double along = (p - c).dot(axis);
      p -= std::copysign(gap, along) * axis;
    }
    const int base = static_cast<int>(tool.vertices.size());
    for (const auto& p : v)
      tool.vertices.push_back(label.centre + (p.x() - width / 2) * x + (p.y() - o.height_mm / 2) * y + (p.z() - o.depth_mm) * z);
    for (std::size_t t = 0; t < 12; ++t) {
      auto tri = strokes.triangles[12 * b + t];
      for (int& i : tri) i = i - static_cast<int>(8 * b) + base;
      tool.triangles.push_back(tri);
    }
  }
  if (tool.triangles.empty()) return piece;
  return mesh_difference(piece, tool);
}

}  // namespace zomefab
