// Segmentation of the model surface by the Shape Diameter Function (paper §3.1): CGAL's
// Surface_mesh_segmentation (SDF per triangle, GMM clustering, graph cut), then every segment
// made one edge-connected patch. Each segment large enough later gets its own cube filling.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

#include "zomefab/mesh.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct SegmentationOptions {
  int clusters = 5;                     // CGAL's number_of_clusters (GMM levels), >= 1
  double smoothing = 0.26;              // CGAL's smoothing_lambda, >= 0 (recommended [0, 1])
  int rays = 25;                        // rays per triangle for the SDF, >= 1
  double cone_angle = 2.0 / 3.0 * M_PI; // SDF cone opening angle, radians, in (0, pi)
  // Above this many triangles the SDF and the graph cut run on a copy decimated to this many
  // (CGAL edge collapse) and labels are carried back by nearest face. 0: never decimate.
  std::size_t max_faces = 20000;
  // Patches smaller than this fraction of the total area are merged into the neighbouring
  // segment with which they share the longest boundary (0: keep every patch).
  double min_area_fraction = 0.005;
};

struct Segmentation {
  std::vector<int> face_segment;  // per triangle of the input mesh, 0..count-1
  int count = 0;
  std::vector<double> area;       // per segment, same units² as the mesh; decreasing
  // Per triangle, CGAL's raw SDF (mesh units, before smoothing and normalization), for
  // diagnostics; -1 where no ray found the opposite side. When the mesh was decimated, the
  // value of the nearest decimated face.
  std::vector<double> sdf;
};

// Segments a closed, outward, manifold triangle mesh (the caller checks: analyze_mesh +
// check_usable). Segments are numbered by decreasing area (segment 0 is the largest; ties by
// lowest triangle index) and each is one patch connected through shared edges. Deterministic.
// Errors: kInvalidArgument for bad options, kInvalidMesh when the triangles do not form a
// manifold surface or contain bad indices.
Result<Segmentation> segment_by_sdf(const TriangleMesh& mesh, const SegmentationOptions& options = {});

}  // namespace zomefab
