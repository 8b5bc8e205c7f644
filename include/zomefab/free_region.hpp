// The free region: the part of the model's interior deep enough below the surface to hold Zome
// parts, leaving room for the printed shell and a clearance. Distances come from CGAL's AABB tree
// over the model's triangles (SurfaceDistance, surface_query.hpp).
#pragma once
#include <Eigen/Core>
#include <memory>

#include "zomefab/frame.hpp"
#include "zomefab/mesh.hpp"
#include "zomefab/surface_query.hpp"

namespace zomefab {

class DistanceField;  // distance_field.hpp

class FreeRegion {
 public:
  FreeRegion(const SurfaceDistance& surface, FreeRegionSpec spec) : surface_(&surface), spec_(spec) {}
  // With a sampled distance field of the same mesh as the fast path: its guaranteed bounds
  // decide most queries and the exact distance is asked only when they cannot. The answers are
  // the exact ones (holds_capsule: up to the same 0.05 mm slack). `field` may be null (exact
  // only); it and `surface` must outlive the FreeRegion.
  FreeRegion(const SurfaceDistance& surface, FreeRegionSpec spec, const DistanceField* field)
      : surface_(&surface), field_(field), spec_(spec) {}
  void set_field(const DistanceField* field) { field_ = field; }
  const DistanceField* field() const { return field_; }

  // A sphere of `radius` about c lies at least depth_mm below the surface.
  bool holds_sphere(const Eigen::Vector3d& c, double radius) const;
  // Every point of the capsule [a,b] with `radius` lies at least depth_mm below the surface.
  // Exact up to the distance queries: bisection with the 1-Lipschitz bound of the distance.
  bool holds_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const;
  const FreeRegionSpec& spec() const { return spec_; }
  const SurfaceDistance& surface() const { return *surface_; }

 private:
  const SurfaceDistance* surface_;
  const DistanceField* field_ = nullptr;
  FreeRegionSpec spec_;
};

}  // namespace zomefab
