#include <gtest/gtest.h>

#include <set>

#include "shapes.hpp"
#include "zomefab/segment_init.hpp"
#include "zomefab/validate.hpp"

using namespace zomefab;

namespace {
std::set<GVec3> positions(const Frame& f) {
  std::set<GVec3> s;
  for (const Ball& b : f.balls) s.insert(b.position);
  return s;
}
}  // namespace

TEST(SegmentInit, HandSegmentedEllipsoidGivesOneValidFrameContainingTheBase) {
  // A long ellipsoid whose two halves are two segments: each half gets its own lattice offset.
  const TriangleMesh mesh = test::make_ellipsoid({0, 0, 0}, {260, 110, 100}, 4);
  const SurfaceDistance surface(mesh);
  const SurfaceSamples samples = sample_surface(mesh, 3000, 3);
  Segmentation seg;
  seg.count = 2;
  seg.area = {0, 0};
  for (const auto& t : mesh.triangles) {
    const double x = (mesh.vertices[static_cast<std::size_t>(t[0])] + mesh.vertices[static_cast<std::size_t>(t[1])] +
                      mesh.vertices[static_cast<std::size_t>(t[2])]).x();
    seg.face_segment.push_back(x < 0 ? 0 : 1);
  }
  seg.area = {1, 1};
  CubeLatticeOptions opt;
  auto base = cube_lattice_frame(mesh, surface, opt);
  ASSERT_TRUE(base);
  auto r = fill_segments(base->frame, mesh, surface, seg, samples, opt);
  ASSERT_TRUE(r) << r.error().message;
  const ValidationReport v = validate_frame(r->frame, &surface);
  EXPECT_TRUE(v.ok()) << v.problems.front();
  EXPECT_EQ(r->frame.component_count(), 1);
  const auto before = positions(base->frame), after = positions(r->frame);
  EXPECT_TRUE(std::includes(after.begin(), after.end(), before.begin(), before.end()));
  // Every ball added by a segment is in the result unless its piece could not be joined.
  if (r->pieces_dropped == 0) EXPECT_EQ(after.size(), before.size() + static_cast<std::size_t>(r->balls_added) +
                                                          static_cast<std::size_t>(r->join_balls));
  EXPECT_GT(r->segments_filled, 0);
}

TEST(SegmentInit, RealModelWithRealSegmentation) {
  auto model = prepare_model(ZOMEFAB_SHARED_DIR "/meshes/bunny.obj", ScaleRequest{400.0, std::nullopt, Axis::kY});
  ASSERT_TRUE(model);
  const SurfaceDistance surface(model->mesh);
  const SurfaceSamples samples = sample_surface(model->mesh, 4000, 1);
  auto seg = segment_by_sdf(model->mesh);
  ASSERT_TRUE(seg);
  CubeLatticeOptions opt;
  auto base = cube_lattice_frame(model->mesh, surface, opt);
  ASSERT_TRUE(base);
  auto r = fill_segments(base->frame, model->mesh, surface, *seg, samples, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->segments_filled, 0);
  EXPECT_GT(r->frame.balls.size(), base->frame.balls.size());
  EXPECT_EQ(r->frame.component_count(), 1);
  const ValidationReport v = validate_frame(r->frame, &surface);
  EXPECT_TRUE(v.ok()) << v.problems.front();
}
