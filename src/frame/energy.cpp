#include "zomefab/energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace zomefab {

const char* distance_mode_name(DistanceMode m) {
  return m == DistanceMode::kSurfaceToBall ? "surface-to-ball" : "ball-to-surface";
}

double forbidden_zone(double d, double L) {
  if (d > L) return 70.0;
  const double a = L / ((L - L / 3) * (L - L / 3));
  return a * (d - L / 3) * (d - L / 3);
}

double distance_cost(double d, double L) { return d * d * (1 + forbidden_zone(d, L)); }

double default_n_target(double surface_area_mm2, double d_norm_mm) {
  // One ball per (1.5 L)² of surface puts a ball within about one B0 length of every point of the
  // shell; a frame of valence ~6 has ~3 struts per ball, so N = balls + struts ≈ 4 × balls.
  const double spacing = 1.5 * d_norm_mm;
  return std::max(20.0, std::round(4.0 * surface_area_mm2 / (spacing * spacing)));
}

EnergyTerms frame_energy(const Frame& frame, const SurfaceSamples& samples, const FreeRegion& region,
                         const EnergyOptions& options) {
  EnergyTerms e;
  const double L = options.d_norm_mm;
  const std::size_t P = frame.balls.size();
  std::vector<Eigen::Vector3d> mm(P);
  for (std::size_t i = 0; i < P; ++i) mm[i] = frame.ball_mm(static_cast<int>(i));
  if (options.mode == DistanceMode::kSurfaceToBall) {
    double sum = 0;
    for (const Eigen::Vector3d& s : samples.points) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& b : mm) best = std::min(best, (s - b).squaredNorm());
      sum += distance_cost(std::sqrt(best), L);
    }
    e.dist = samples.size() ? sum / (L * L * static_cast<double>(samples.size())) : 0;
  } else {
    double sum = 0;
    for (const auto& b : mm) sum += distance_cost(std::abs(region.surface().signed_distance(b)), L);
    e.dist = P ? sum / (L * L * static_cast<double>(P)) : 0;
  }
  // Regularity: per ball, |smallest angle between its struts − 90°|, averaged over balls.
  std::vector<std::vector<int>> used(P);
  for (const Strut& s : frame.struts) {
    used[static_cast<std::size_t>(s.ball_a)].push_back(s.hole_a);
    used[static_cast<std::size_t>(s.ball_b)].push_back(s.hole_b);
  }
  double reg = 0, val = 0;
  for (const auto& h : used) {
    if (h.size() >= 2) {
      double best = std::numbers::pi;
      for (std::size_t i = 0; i < h.size(); ++i)
        for (std::size_t j = i + 1; j < h.size(); ++j)
          best = std::min(best, std::acos(std::clamp(hole(h[i]).unit.dot(hole(h[j]).unit), -1.0, 1.0)));
      reg += std::abs(best - std::numbers::pi / 2);
    }
    const double v = static_cast<double>(h.size());
    val += (v - 6) * (v - 6) / 6;
  }
  e.reg = P ? reg / static_cast<double>(P) : 0;
  e.val = val;
  const double N = static_cast<double>(P + frame.struts.size());
  const double nt = options.n_target > 0 ? options.n_target : default_n_target(samples.area, L);
  e.sim = (N - nt) * (N - nt) / nt;
  const EnergyWeights& w = options.weights;
  e.total = w.dist * e.dist + w.reg * e.reg + w.val * e.val + w.sim * e.sim;
  return e;
}

}  // namespace zomefab
