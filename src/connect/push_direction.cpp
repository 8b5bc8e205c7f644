// The directions a piece may come in along (connect.hpp, push_direction): the 62 holes', then
// finer ones for pieces without pegs.
#include <algorithm>
#include <cmath>

#include "zomefab/connect.hpp"

namespace zomefab {

Eigen::Vector3d push_direction(const Frame& frame, int index) {
  if (index < kHoleCount) return frame.transform.direction_to_mm(hole(index).unit);
  // Fibonacci points: kFineDirections nearly equal areas, neighbours about
  // sqrt(4π / kFineDirections) apart (3.2° for 4,000).
  const int k = index - kHoleCount;
  const double z = 1 - 2 * (k + 0.5) / kFineDirections, r = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = k * 2.39996322972865332;  // the golden angle, radians
  return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z).normalized();
}

}  // namespace zomefab
