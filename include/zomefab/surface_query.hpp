// Queries against a closed triangle mesh: distance, inside test and first ray hits (CGAL AABB
// trees over the triangles). Mesh-level tools: the frame, the shell, the partition and the
// connectors all ask them. Implementations: src/mesh/cgal_distance.cpp, src/mesh/cgal_raycast.cpp.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "zomefab/mesh.hpp"

namespace zomefab {

// Signed distance to a closed, outward triangle mesh: positive inside.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const TriangleMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  double unsigned_distance(const Eigen::Vector3d& p) const;
  bool inside(const Eigen::Vector3d& p) const;
  double signed_distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// First hits of rays with a closed triangle mesh (CGAL AABB tree).
class SurfaceRaycaster {
 public:
  explicit SurfaceRaycaster(const TriangleMesh& mesh);
  ~SurfaceRaycaster();
  SurfaceRaycaster(SurfaceRaycaster&&) noexcept;
  SurfaceRaycaster& operator=(SurfaceRaycaster&&) noexcept;
  struct Hit {
    double t;                  // distance along the (unit) direction
    Eigen::Vector3d point;
    Eigen::Vector3d normal;    // outward unit normal of the triangle hit
    int triangle = -1;         // index of the triangle hit in the mesh given to the constructor
  };
  std::optional<Hit> first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir) const;
  // The first hit among the triangles [first, end) only (one part of a mesh made of several
  // concatenated, without a tree of its own).
  std::optional<Hit> first_hit_among(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, int first, int end) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zomefab
