#include "zomefab/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace zomefab {

std::vector<PegLanding> peg_landings(const Frame& frame, const SurfaceRaycaster& rays, const CoverageOptions& options) {
  std::vector<std::uint64_t> used(frame.balls.size(), 0);
  for (const Strut& s : frame.struts) {
    used[static_cast<std::size_t>(s.ball_a)] |= std::uint64_t{1} << s.hole_a;
    used[static_cast<std::size_t>(s.ball_b)] |= std::uint64_t{1} << s.hole_b;
  }
  std::vector<PegLanding> out;
  for (std::size_t b = 0; b < frame.balls.size(); ++b) {
    const Eigen::Vector3d c = frame.ball_mm(static_cast<int>(b));
    for (const Hole& h : holes()) {
      if ((used[b] >> h.index) & 1) continue;
      const Eigen::Vector3d u = frame.transform.direction_to_mm(h.unit);
      const auto hit = rays.first_hit(c, u);
      if (!hit) continue;
      // The inner surface lies one shell thickness inside, measured along the surface normal.
      const double cosine = std::max(0.2, std::abs(u.dot(hit->normal)));
      const double reach = hit->t - options.shell_thickness_mm / cosine;
      if (reach > options.peg_reach_mm) continue;
      out.push_back({static_cast<int>(b), h.index, hit->point, hit->normal, reach, hit->triangle});
    }
  }
  return out;
}

Coverage measure_coverage(const Frame& frame, const SurfaceSamples& samples, const SurfaceRaycaster& rays,
                          const CoverageOptions& options) {
  Coverage cov;
  if (samples.size() == 0 || frame.balls.empty()) return cov;
  std::vector<Eigen::Vector3d> balls;
  for (std::size_t b = 0; b < frame.balls.size(); ++b) balls.push_back(frame.ball_mm(static_cast<int>(b)));
  std::vector<double> d(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& b : balls) best = std::min(best, (samples.points[s] - b).squaredNorm());
    d[s] = std::sqrt(best);
  }
  double sum = 0;
  for (double x : d) sum += x;
  cov.mean = sum / static_cast<double>(d.size());
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  cov.p95 = sorted[static_cast<std::size_t>(std::floor(0.95 * static_cast<double>(sorted.size() - 1)))];
  cov.max = sorted.back();

  std::size_t free_holes = 0;
  for (std::size_t b = 0; b < frame.balls.size(); ++b) free_holes += kHoleCount;
  free_holes -= 2 * frame.struts.size();
  cov.free_holes = static_cast<int>(free_holes);
  const auto landings = peg_landings(frame, rays, options);
  cov.landing_points = static_cast<int>(landings.size());
  // Samples within the landing radius of a landing point, through a hash grid of landings.
  const double r = options.landing_radius_mm;
  std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3d>> grid;
  const auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (static_cast<std::uint64_t>(i & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(j & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(k & 0x1FFFFF);
  };
  const auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / r)); };
  for (const auto& l : landings) grid[key(cell(l.point.x()), cell(l.point.y()), cell(l.point.z()))].push_back(l.point);
  std::size_t held = 0;
  for (const auto& p : samples.points) {
    bool ok = false;
    const std::int64_t ci = cell(p.x()), cj = cell(p.y()), ck = cell(p.z());
    for (std::int64_t i = ci - 1; i <= ci + 1 && !ok; ++i)
      for (std::int64_t j = cj - 1; j <= cj + 1 && !ok; ++j)
        for (std::int64_t k = ck - 1; k <= ck + 1 && !ok; ++k) {
          const auto it = grid.find(key(i, j, k));
          if (it == grid.end()) continue;
          for (const auto& q : it->second)
            if ((q - p).squaredNorm() <= r * r) {
              ok = true;
              break;
            }
        }
    held += ok;
  }
  cov.peg_fraction = static_cast<double>(held) / static_cast<double>(samples.size());
  return cov;
}

}  // namespace zomefab
