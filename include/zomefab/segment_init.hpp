// The paper's initialization with segments (§3.1): each segment of the SDF segmentation large
// enough gets its own cube filling, at the translation that fits it best, on one exact lattice
// shared by all, and the pieces are joined into one connected frame by real struts.
#pragma once
#include <vector>

#include "zomefab/cube_lattice.hpp"
#include "zomefab/frame.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/segmentation.hpp"
#include "zomefab/surface_samples.hpp"

namespace zomefab {

struct SegmentFillOptions {
  double min_area_fraction = 0.04;  // segments smaller than this share of the surface are not filled
  CatalogueOptions join_parts;      // struts that may join pieces
  int max_join_struts = 2;          // a join is a path of 1 or 2 struts
};

struct SegmentFillResult {
  Frame frame;
  int segments_filled = 0;      // segments that got cubes of their own
  int balls_added = 0;          // balls beyond the base frame
  int pieces_joined = 0;        // separate pieces joined to the frame by a path of struts
  int pieces_dropped = 0;       // pieces no path could join (left out)
  int join_struts = 0;          // struts of those paths
  int join_balls = 0;           // balls of those paths
};

// `base` is the whole-model cube frame (its rotation and translation define the shared
// lattice); `samples` carry triangle ids so that a cube is given to the segment of the surface
// nearest its centre. The result is one connected, valid frame containing `base`.
Result<SegmentFillResult> fill_segments(const Frame& base, const TriangleMesh& mesh, const SurfaceDistance& surface,
                                        const Segmentation& segmentation, const SurfaceSamples& samples,
                                        const CubeLatticeOptions& lattice, const SegmentFillOptions& options = {});

}  // namespace zomefab
