// Pictures of meshes for people who share them (report/*.png): an orthographic, flat-shaded,
// z-buffered drawing, written as PNG. src/report/picture.cpp.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row by row from the top, 3 bytes a pixel
};

struct DrawnMesh {
  const TriangleMesh* mesh = nullptr;
  std::array<std::uint8_t, 3> colour{200, 200, 200};
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // moved by this when drawn (an exploded view)
};

// Looking along `direction` (towards the scene) with `up` up; the scene's box fills the picture
// less a margin. Light from the viewer and from above; the background light grey.
Picture draw_meshes(const std::vector<DrawnMesh>& meshes, const Eigen::Vector3d& direction, const Eigen::Vector3d& up, int width,
                    int height);

// The colour of piece `index`: golden-ratio steps of hue, so that neighbours differ (the
// assembled 3MF, the pictures and the report's 3D view use the same).
std::array<std::uint8_t, 3> piece_colour(int index);

// PNG (8-bit RGB, zlib): what any viewer opens.
std::string png_bytes(const Picture& picture);

// Spheres and cylinders for a frame's balls and struts (for the pictures): `balls` centres,
// `struts` pairs of centres with a radius; low-poly, closed.
TriangleMesh sphere_mesh(const Eigen::Vector3d& centre, double radius, int levels = 1);
TriangleMesh cylinder_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, int sides = 8);

}  // namespace zomefab
