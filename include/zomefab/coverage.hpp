// How well a frame serves the shell: distances from the surface to the nearest ball, and where
// the frame's free holes can take a printed peg.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/surface_query.hpp"
#include "zomefab/surface_samples.hpp"

namespace zomefab {

struct CoverageOptions {
  // A peg reaches from the shell's inner surface into a ball's free hole. Reach: at most one B1
  // strut (74.9 mm) from the ball centre to the inner surface along the hole's axis.
  double peg_reach_mm = 74.9;
  double shell_thickness_mm = 2.5;
  // A surface point is "held" when a peg can land within this distance of it (a piece about
  // 50 mm across around each landing point).
  double landing_radius_mm = 25.0;
};

struct Coverage {
  // Distance from surface samples to the nearest ball centre (mm).
  double mean = 0, p95 = 0, max = 0;
  // Fraction of the surface within landing_radius of a peg landing point.
  double peg_fraction = 0;
  int landing_points = 0;  // free holes whose axis meets the inner surface within reach
  int free_holes = 0;
};

Coverage measure_coverage(const Frame& frame, const SurfaceSamples& samples, const SurfaceRaycaster& rays,
                          const CoverageOptions& options = {});

// A peg landing point: ball, hole, where its axis meets the outer surface, and the peg length.
struct PegLanding {
  int ball, hole;
  Eigen::Vector3d point, normal;
  double reach_mm;  // ball centre to the inner surface along the axis
  // Triangle of the surface mesh the axis hits (the piece hanging on this landing must hold
  // it); -1 when unknown, e.g. hand-made landings: the partition then takes the triangle whose
  // centroid is nearest `point`.
  int triangle = -1;
};
std::vector<PegLanding> peg_landings(const Frame& frame, const SurfaceRaycaster& rays, const CoverageOptions& options = {});

}  // namespace zomefab
