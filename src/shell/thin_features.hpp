// Where the model is thinner than the printer can make (pieces.hpp's min_feature): how far each
// model vertex moves so that no wall and no gap is thinner. Mesh level (exact ray casts); the
// cut applies the shift to its distance band (cut_pieces.cpp, shift_thin_features).
#pragma once
#include <cstddef>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab::detail {

// How far each model vertex moves so that no wall and no gap is thinner than `min_feature`: out
// by (min_feature - thickness) / 2 where the ray from a triangle's centroid along the inward
// normal meets the surface sooner (a fin, a knife edge), in by (min_feature - gap) / 2 where the
// outward ray does (a crack, a slit between two parts). A vertex takes its incident triangles'
// largest shift each way (sampled at the centroid and near the vertex).
struct ThinFeatures {
  std::vector<double> vertex_shift_mm;  // > 0 out, < 0 in
  std::size_t wall_triangles = 0, gap_triangles = 0;
  double wall_area_mm2 = 0, gap_area_mm2 = 0;
};
ThinFeatures thin_feature_shift(const TriangleMesh& m, double min_feature);

}  // namespace zomefab::detail
