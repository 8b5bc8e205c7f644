// zomefab_shapes DIR: writes the generated models of the robustness corpus (docs/results.md,
// "Generated models") as OBJ files into DIR. They stand in for the models users bring that the
// shared set lacks: limbs pressed against a body and a tail along the back a few shell
// thicknesses away (the squirrel of issue 10), handles (genus 2 and 3), thin fins and ears, flat
// bases and sharp-edged CAD parts with holes; and creatures drawn from a seed, which nobody chose; and models of two separate parts (two figures, a figure on a plinth). Organic shapes are signed-distance functions meshed
// by OpenVDB (closed, manifold, bumpy like a scan); CAD parts are unions of grid cells
// (tests/shapes.hpp), with exact flat faces and sharp edges. Deterministic: the creatures' randomness is seeded.
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <string>

#include "shapes.hpp"
#include "zomefab/mesh.hpp"

namespace {

using zomefab::TriangleMesh;
using V = Eigen::Vector3d;

// Signed distances (negative inside), in mm.
double sphere(const V& p, const V& c, double r) { return (p - c).norm() - r; }
// Not an exact distance off the surface, but the right sign and close near it.
double ellipsoid(const V& p, const V& c, const V& r) {
  const V q = (p - c).cwiseQuotient(r);
  const double k = q.norm();
  return (k - 1) * r.minCoeff();
}
double capsule(const V& p, const V& a, const V& b, double ra, double rb) {
  const V ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}
double torus(const V& p, const V& c, double big, double small) {  // axis z
  const V q = p - c;
  return std::hypot(std::hypot(q.x(), q.y()) - big, q.z()) - small;
}
double box(const V& p, const V& c, const V& half) {
  const V d = (p - c).cwiseAbs() - half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}
// Polynomial smooth minimum: blends two shapes over about k mm, as sculpted joints are.
double smin(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1 - h);
}
double bumps(const V& p, double amplitude, double period) {
  const double w = 2 * M_PI / period;
  return amplitude * std::sin(w * p.x() + 0.3) * std::sin(w * 0.83 * p.y() + 1.1) * std::sin(w * 1.17 * p.z() + 0.7);
}

// The connected part with the most triangles: bumps can leave specks of a few triangles in a
// 2 mm gap, which a scan's clean-up would have removed.
TriangleMesh largest_part(const TriangleMesh& m) {
  const std::vector<int> part = zomefab::triangle_parts(m);
  std::vector<int> count(m.triangles.size(), 0);
  for (int p : part) ++count[static_cast<std::size_t>(p)];
  const int keep = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  TriangleMesh out;
  std::vector<int> index(m.vertices.size(), -1);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    if (part[f] != keep) continue;
    std::array<int, 3> u{};
    for (int c = 0; c < 3; ++c) {
      if (index[t[c]] < 0) index[t[c]] = static_cast<int>(out.vertices.size()), out.vertices.push_back(m.vertices[t[c]]);
      u[c] = index[t[c]];
    }
    out.triangles.push_back(u);
  }
  return out;
}

// Wound outward: positive volume.
TriangleMesh outward(TriangleMesh m) {
  double volume = 0;
  for (const auto& t : m.triangles) volume += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  if (volume < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// Meshes {sdf < 0} inside [lo, hi] at `voxel` mm: OpenVDB's level set mesher, quads split.
TriangleMesh mesh_implicit(const std::function<double(const V&)>& sdf, const V& lo, const V& hi, double voxel) {
  const float band = static_cast<float>(3 * voxel);
  auto grid = openvdb::FloatGrid::create(band);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = grid->getAccessor();
  const openvdb::Coord a(static_cast<int>(std::floor(lo.x() / voxel)) - 4, static_cast<int>(std::floor(lo.y() / voxel)) - 4,
                         static_cast<int>(std::floor(lo.z() / voxel)) - 4);
  const openvdb::Coord b(static_cast<int>(std::ceil(hi.x() / voxel)) + 4, static_cast<int>(std::ceil(hi.y() / voxel)) + 4,
                         static_cast<int>(std::ceil(hi.z() / voxel)) + 4);
  for (int i = a.x(); i <= b.x(); ++i)
    for (int j = a.y(); j <= b.y(); ++j)
      for (int k = a.z(); k <= b.z(); ++k) {
        const double d = sdf(V(i, j, k) * voxel);
        if (std::abs(d) < band) acc.setValue(openvdb::Coord(i, j, k), static_cast<float>(d));
      }
  openvdb::tools::signedFloodFill(grid->tree());
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, 0.0);
  TriangleMesh m;
  for (const auto& q : points) m.vertices.emplace_back(q.x(), q.y(), q.z());
  for (const auto& t : tris) m.triangles.push_back({int(t[0]), int(t[2]), int(t[1])});
  for (const auto& q : quads) {
    m.triangles.push_back({int(q[0]), int(q[2]), int(q[1])});
    m.triangles.push_back({int(q[0]), int(q[3]), int(q[2])});
  }
  return outward(largest_part(m));
}

// A sitting squirrel, 330 mm: arms down along the belly and a bushy tail up the back, each 2 mm
// off the body over most of its length, joined to it at the shoulders and the base.
TriangleMesh squirrel() {
  const auto sdf = [](const V& p) {
    double d = ellipsoid(p, V(0, 0, 110), V(62, 58, 95));                     // body
    d = smin(d, sphere(p, V(0, -8, 238), 48), 14);                           // head
    d = smin(d, ellipsoid(p, V(0, -52, 228), V(20, 22, 17)), 8);             // snout
    for (double s : {-1.0, 1.0}) {
      d = smin(d, capsule(p, V(s * 22, -4, 270), V(s * 30, 0, 318), 9, 4), 6);  // ears
      d = smin(d, ellipsoid(p, V(s * 30, -25, 30), V(24, 40, 16)), 10);         // feet
      // Arms: shoulder inside the body, hand 2 mm in front of the belly (body at y = -58 at z = 110).
      d = std::min(d, smin(capsule(p, V(s * 30, -30, 170), V(s * 22, -58 - 11 - 2, 112), 13, 11),
                           sphere(p, V(s * 14, -58 - 9 - 2, 104), 9), 4));
    }
    // Tail: from the base behind the body up the back 2 mm off it, then curling forward.
    const V t0(0, 35, 45), t1(0, 58 + 24 + 2, 110), t2(0, 58 + 2, 215), t3(0, 20, 300);
    double tail = smin(capsule(p, t0, t1, 20, 24), capsule(p, t1, t2, 24, 22), 6);
    tail = smin(tail, capsule(p, t2, t3, 22, 16), 6);
    d = std::min(d, tail);
    return d + bumps(p, 1.2, 14);
  };
  return mesh_implicit(sdf, V(-90, -110, -2), V(90, 120, 330), 3.0);
}

// Two tori fused side by side (genus 2), on a flat-bottomed base plate: handles, and a base.
TriangleMesh pretzel() {
  const auto sdf = [](const V& p) {
    // Standing up: axes along y, so the holes are seen from the front.
    const V q(p.x(), p.z() - 95, p.y());
    double d = smin(torus(q, V(-62, 0, 0), 58, 20), torus(q, V(62, 0, 0), 58, 20), 10);
    d = smin(d, box(p, V(0, 0, 10), V(110, 40, 10)), 12);
    return d;
  };
  return mesh_implicit(sdf, V(-150, -50, -2), V(150, 50, 200), 2.2);
}

// A fish, 340 mm long and 155 mm tall: dorsal and tail fins 2.4 mm thick, pectoral fins about 3 mm.
TriangleMesh fish() {
  const auto sdf = [](const V& p) {
    double d = ellipsoid(p, V(0, 0, 0), V(150, 36, 60));
    // Fins: thin boxes (half thickness 1.2 mm), blended a little at the root.
    d = smin(d, box(p, V(-10, 0, 70), V(50, 1.2, 25)), 6);               // dorsal
    d = smin(d, box(p, V(-165, 0, 0), V(25, 1.2, 55)), 6);               // tail
    for (double s : {-1.0, 1.0})
      d = smin(d, capsule(p, V(40, s * 30, -20), V(10, s * 70, -45), 1.6, 1.4), 4);  // pectoral
    return d + bumps(p, 0.6, 20);
  };
  return mesh_implicit(sdf, V(-195, -80, -70), V(155, 80, 100), 1.4);
}

// A bust with two long ears (a hare), 332 mm tall: ears 18 mm thick tapering to 14, 133 mm long.
TriangleMesh hare() {
  const auto sdf = [](const V& p) {
    double d = ellipsoid(p, V(0, 0, 60), V(80, 60, 60));                     // shoulders
    d = smin(d, ellipsoid(p, V(0, -5, 150), V(52, 56, 58)), 20);             // head
    for (double s : {-1.0, 1.0})
      d = smin(d, capsule(p, V(s * 20, 5, 190), V(s * 45, 15, 320), 9, 7), 8);
    return d + bumps(p, 0.8, 11);
  };
  return mesh_implicit(sdf, V(-90, -70, -2), V(90, 70, 332), 2.0);
}

// A CAD part: an L-bracket with a gusset, two through holes in the base, a slot in the upright,
// sharp edges and flat faces (grid cells: exact).
TriangleMesh bracket() {
  const auto solid = [](const V& c) {
    const bool base = c.z() < 20;
    const bool upright = c.x() < 25;
    const bool gusset = c.y() > 45 && c.y() < 55 && c.x() < 25 + (160 - c.z()) * 0.6 && c.z() < 160;
    const bool hole = c.z() < 20 && (std::hypot(c.x() - 130, c.y() - 25) < 12 || std::hypot(c.x() - 130, c.y() - 75) < 12);
    const bool slot = c.x() < 25 && c.z() > 80 && c.z() < 140 && std::abs(c.y() - 25) < 8;
    return (base || upright || gusset) && !hole && !slot;
  };
  std::array<std::vector<double>, 3> axes{std::vector<double>{0, 170}, {0, 100}, {0, 200}};
  return zomefab::test::make_cells(axes, 2.5, solid);
}

// A stepped housing: a hollow box open at the bottom, with bosses (a thin-walled CAD shape).
TriangleMesh housing() {
  const auto solid = [](const V& c) {
    const bool outer = c.z() < 120;
    const bool cavity = c.x() > 12 && c.x() < 188 && c.y() > 12 && c.y() < 138 && c.z() < 100;
    const bool boss = c.z() >= 120 && c.z() < 150 && std::hypot(c.x() - 100, c.y() - 75) < 40 &&
                      std::hypot(c.x() - 100, c.y() - 75) > 16;
    return (outer && !cavity) || boss;
  };
  std::array<std::vector<double>, 3> axes{std::vector<double>{0, 200}, {0, 150}, {0, 150}};
  return zomefab::test::make_cells(axes, 2.5, solid);
}

// A creature drawn at random from `seed` (the same seed, the same model on every machine: only
// mt19937's own output is used, no std distribution): a body, a head on a neck, and three to
// six limbs from points of the body outwards, a few crossing each other or lying along the body,
// some blended in and some joined with a hard crease, each 8-30 mm thick; bumpy like a scan.
// The cases nobody chose: what a build must survive beyond the models picked to test it.
TriangleMesh creature(unsigned seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0); };
  const V body(uniform(50, 80), uniform(40, 70), uniform(60, 100));
  const double head_r = uniform(28, 48);
  const V head(uniform(-20, 20), uniform(-30, 0), 110 + body.z() + uniform(0, 30));
  struct Limb {
    V a, b;
    double ra, rb, blend;
  };
  std::vector<Limb> limbs;
  const int count = 3 + static_cast<int>(rng() % 4);
  for (int k = 0; k < count; ++k) {
    const double phi = uniform(0, 2 * M_PI), z = uniform(-0.9, 0.9);
    const V dir(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    const V a = V(0, 0, 110) + 0.7 * dir.cwiseProduct(body);
    // Out and turned down or sideways: some run along the body a few mm off it.
    const V out = (dir + V(uniform(-0.8, 0.8), uniform(-0.8, 0.8), uniform(-1.2, 0.4))).normalized();
    limbs.push_back({a, a + uniform(50, 150) * out, uniform(10, 30), uniform(8, 22), uniform(0, 1) < 0.3 ? 0.0 : uniform(4, 16)});
  }
  const auto sdf = [=](const V& p) {
    double d = ellipsoid(p, V(0, 0, 110), body);
    d = smin(d, capsule(p, V(0, 0, 110 + 0.6 * body.z()), head, 0.5 * head_r, 0.6 * head_r), 10);  // neck
    d = smin(d, sphere(p, head, head_r), 12);
    for (const Limb& l : limbs) {
      const double c = capsule(p, l.a, l.b, l.ra, l.rb);
      d = l.blend > 0 ? smin(d, c, l.blend) : std::min(d, c);
    }
    return d + bumps(p, 1.0, 17);
  };
  V lo(-body.x(), -body.y(), 110 - body.z()), hi(body.x(), body.y(), 110 + body.z());
  lo = lo.cwiseMin(head - V::Constant(head_r)), hi = hi.cwiseMax(head + V::Constant(head_r));
  for (const Limb& l : limbs) {
    const double r = std::max(l.ra, l.rb);
    lo = lo.cwiseMin(l.a.cwiseMin(l.b) - V::Constant(r)), hi = hi.cwiseMax(l.a.cwiseMax(l.b) + V::Constant(r));
  }
  return mesh_implicit(sdf, lo - V::Constant(4), hi + V::Constant(4), 2.5);
}

// Models of separate parts, as users have them: two figures in one file, a statue on a plinth
// it only stands on. Each part is its own closed surface; no strut can join them.
TriangleMesh apart(TriangleMesh a, const TriangleMesh& b, const V& shift) {
  const int base = static_cast<int>(a.vertices.size());
  for (const V& v : b.vertices) a.vertices.push_back(v + shift);
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return a;
}

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const V& v : m.vertices) b.extend(v);
  return b;
}

TriangleMesh pair() {  // creatures 1 and 4 side by side along x, 40 mm apart
  const TriangleMesh a = creature(1), b = creature(4);
  const double dx = bounds(a).max().x() + 40 - bounds(b).min().x();
  return apart(a, b, V(dx, 0, 0));
}

TriangleMesh plinth() {  // creature 3 standing 1 mm above a separate 60 mm plinth
  const TriangleMesh c = creature(3);
  const Eigen::AlignedBox3d b = bounds(c);
  const TriangleMesh base = zomefab::test::make_box(V(b.min().x() - 20, b.min().y() - 20, b.min().z() - 61),
                                                    V(b.max().x() + 20, b.max().y() + 20, b.min().z() - 1));
  return apart(c, base, V::Zero());
}

// Primitives as CAD programs export them: few, long triangles (a cube of 12; a cylinder of 64
// strips 300 mm long with fanned caps; poles of slivers on a UV sphere), which the partition and
// its seams meet on nothing else here.
TriangleMesh cube() {
  return zomefab::test::make_box(V::Zero(), V::Constant(100));
}

// A grid of (rows + 1) × columns points wrapped in the columns (and in the rows when
// `closed_rows`), two triangles per cell, wound outward by `outward`.
TriangleMesh wrapped_grid(int rows, int columns, bool closed_rows, const std::function<V(int, int)>& point) {
  TriangleMesh m;
  const int ring_count = closed_rows ? rows : rows + 1;
  for (int i = 0; i < ring_count; ++i)
    for (int j = 0; j < columns; ++j) m.vertices.push_back(point(i, j));
  const auto at = [&](int i, int j) { return (i % ring_count) * columns + (j % columns); };
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < columns; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Closes an open wrapped_grid (its first and last rings of `columns` points) with a fan from
// `first` and one from `last`, as CAD exporters cap a cylinder and close a sphere's poles.
void fan_ends(TriangleMesh& m, int columns, const V& first, const V& last) {
  const int apex = static_cast<int>(m.vertices.size()), ring = apex - columns;
  m.vertices.push_back(first);
  m.vertices.push_back(last);
  for (int j = 0; j < columns; ++j) {
    m.triangles.push_back({apex, j, (j + 1) % columns});
    m.triangles.push_back({apex + 1, ring + (j + 1) % columns, ring + j});
  }
}

TriangleMesh cylinder() {  // r 100 mm, 300 mm long, lying along y
  constexpr int kSides = 64;
  TriangleMesh m = wrapped_grid(1, kSides, false, [](int i, int j) {
    const double a = 2 * M_PI * j / kSides;
    return V(100 * std::cos(a), 300.0 * i, 100 + 100 * std::sin(a));
  });
  fan_ends(m, kSides, V(0, 0, 100), V(0, 300, 100));
  return outward(m);
}

TriangleMesh uv_sphere() {  // r 100 mm, 48 rings of 96
  constexpr int kRings = 48, kColumns = 96;
  TriangleMesh m = wrapped_grid(kRings - 2, kColumns, false, [](int i, int j) {
    const double polar = M_PI * (i + 1) / kRings, a = 2 * M_PI * j / kColumns;
    return V(100 * std::sin(polar) * std::cos(a), 100 * std::sin(polar) * std::sin(a), 100 + 100 * std::cos(polar));
  });
  fan_ends(m, kColumns, V(0, 0, 200), V(0, 0, 0));
  return outward(m);
}

TriangleMesh ring() {  // a torus standing up: R 150 mm, tube r 60, 96 × 48 quads
  constexpr int kAround = 96, kTube = 48;
  return outward(wrapped_grid(kAround, kTube, true, [](int i, int j) {
    const double u = 2 * M_PI * i / kAround, v = 2 * M_PI * j / kTube;
    return V((150 + 60 * std::cos(v)) * std::cos(u), 60 * std::sin(v), 210 + (150 + 60 * std::cos(v)) * std::sin(u));
  }));
}

bool write_obj(const TriangleMesh& m, const std::filesystem::path& path, const std::string& what) {
  std::ofstream out(path);
  out << "# zomefab_shapes: " << what << "\n";
  char line[96];
  for (const auto& v : m.vertices) {
    // Modelled z-up; written y-up, as OBJ files usually are (the build's default up axis).
    std::snprintf(line, sizeof line, "v %.5f %.5f %.5f\n", v.x(), v.z(), -v.y());
    out << line;
  }
  for (const auto& t : m.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: zomefab_shapes DIR   (writes the generated corpus models as OBJ files)\n";
    return 2;
  }
  openvdb::initialize();
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  struct Shape {
    const char* name;
    const char* what;
    TriangleMesh (*make)();
  };
  const Shape shapes[] = {
      {"squirrel", "a sitting squirrel: arms and tail 2 mm off the body", squirrel},
      {"pretzel", "two fused tori on a base plate (genus 2)", pretzel},
      {"fish", "a body with 2.4 mm fins", fish},
      {"hare", "a bust with long thin ears", hare},
      {"bracket", "an L-bracket with holes, a slot and a gusset (sharp edges)", bracket},
      {"housing", "a hollow box open at the bottom, with a boss (thin walls)", housing},
      {"cube", "a cube of 12 triangles", cube},
      {"cylinder", "a 64-sided cylinder lying down, fanned caps", cylinder},
      {"sphere", "a UV sphere, slivers at the poles", uv_sphere},
      {"ring", "a torus standing up (genus 1), 96 x 48 quads", ring},
      {"creature1", "a creature drawn at random, seed 1", [] { return creature(1); }},
      {"creature2", "a creature drawn at random, seed 2", [] { return creature(2); }},
      {"creature3", "a creature drawn at random, seed 3", [] { return creature(3); }},
      {"creature4", "a creature drawn at random, seed 4", [] { return creature(4); }},
      {"creature5", "a creature drawn at random, seed 5", [] { return creature(5); }},
      {"creature6", "a creature drawn at random, seed 6", [] { return creature(6); }},
      {"creature7", "a creature drawn at random, seed 7", [] { return creature(7); }},
      {"creature8", "a creature drawn at random, seed 8", [] { return creature(8); }},
      {"pair", "creatures 1 and 4 side by side, 40 mm apart (two parts)", pair},
      {"plinth", "creature 3 standing 1 mm above a separate plinth (two parts)", plinth},
  };
  int failed = 0;
  for (const auto& s : shapes) {
    const TriangleMesh m = s.make();
    const auto report = zomefab::analyze_mesh(m);
    const auto usable = zomefab::check_usable(report);
    const auto path = dir / (std::string(s.name) + ".obj");
    const bool written = write_obj(m, path, s.what);
    std::cout << path.string() << ": " << m.triangles.size() << " triangles, " << report.components << " part(s), "
              << (usable.ok() ? "usable" : "NOT usable: " + usable.error().message) << '\n';
    if (!written || !usable.ok()) ++failed;
  }
  return failed ? 1 : 0;
}
