// Points spread uniformly by area over the model's surface, deterministic for a given seed.
// The frame energy measures, for each sample, how far the nearest ball is.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // outward unit normals of the triangles they lie on
  std::vector<int> triangles;
  double area = 0;                       // total surface area (mm²); each sample stands for area/size
  std::size_t size() const { return points.size(); }
};

// `count` samples, area-weighted; the same mesh, count and seed give the same samples.
SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed = 1);

double surface_area(const TriangleMesh& mesh);

}  // namespace zomefab
