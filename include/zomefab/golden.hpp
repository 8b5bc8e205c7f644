// Exact numbers of the golden field Z[φ] = { a + b·φ : a, b integers }, φ = (1+√5)/2.
// Every Zome ball position is a 3-vector of these; arithmetic, comparison and hashing are exact.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace zomefab {

inline constexpr double kPhi = 1.6180339887498948482;

// Largest |a| or |b| of a coordinate read from a file (frame.json, .vZome, VEF). A 2 m frame's
// balls lie within a few thousand lattice units of the origin; with both parts below 10^6, the
// products and sums of squares the geometry takes (about 10 terms of a·b) stay far inside 64 bits,
// where unbounded input overflowed them in `validate` (undefined behaviour).
inline constexpr std::int64_t kMaxFileCoordinate = 1'000'000;

struct Golden {
  std::int64_t a = 0;  // rational part
  std::int64_t b = 0;  // coefficient of φ

  constexpr Golden() = default;
  constexpr Golden(std::int64_t a_, std::int64_t b_) : a(a_), b(b_) {}
  static constexpr Golden phi() { return {0, 1}; }
  // φ^k for any integer k (φ^-1 = φ - 1).
  static Golden phi_pow(int k);

  double to_double() const { return static_cast<double>(a) + static_cast<double>(b) * kPhi; }
  // Exact sign (-1, 0, +1) of a + bφ.
  int sign() const;
  bool is_zero() const { return a == 0 && b == 0; }
  // Both parts within ±kMaxFileCoordinate.
  bool within_file_bound() const { return a >= -kMaxFileCoordinate && a <= kMaxFileCoordinate && b >= -kMaxFileCoordinate && b <= kMaxFileCoordinate; }

  friend constexpr Golden operator+(Golden x, Golden y) { return {x.a + y.a, x.b + y.b}; }
  friend constexpr Golden operator-(Golden x, Golden y) { return {x.a - y.a, x.b - y.b}; }
  friend constexpr Golden operator-(Golden x) { return {-x.a, -x.b}; }
  // (a+bφ)(c+dφ) = (ac+bd) + (ad+bc+bd)φ, because φ² = φ + 1.
  friend constexpr Golden operator*(Golden x, Golden y) {
    return {x.a * y.a + x.b * y.b, x.a * y.b + x.b * y.a + x.b * y.b};
  }
  Golden& operator+=(Golden y) { return *this = *this + y; }
  Golden& operator-=(Golden y) { return *this = *this - y; }
  Golden& operator*=(Golden y) { return *this = *this * y; }
  friend constexpr bool operator==(Golden x, Golden y) = default;
  // Ordering by value (exact), not lexicographic.
  friend bool operator<(Golden x, Golden y) { return (x - y).sign() < 0; }
  friend bool operator>(Golden x, Golden y) { return (x - y).sign() > 0; }
  friend bool operator<=(Golden x, Golden y) { return (x - y).sign() <= 0; }
  friend bool operator>=(Golden x, Golden y) { return (x - y).sign() >= 0; }

  // Exact division, if the quotient is in Z[φ] (norm-based: (a+bφ)^-1 = conj / N).
  std::optional<Golden> divide_exact(Golden d) const;

  // vZome's text form "a b"; parse also accepts "a/2 b/2" halves only when they cancel to integers.
  std::string to_string() const;
  static std::optional<Golden> parse(std::string_view a_text, std::string_view b_text);
};

struct GVec3 {
  Golden x, y, z;

  friend constexpr GVec3 operator+(const GVec3& p, const GVec3& q) { return {p.x + q.x, p.y + q.y, p.z + q.z}; }
  friend constexpr GVec3 operator-(const GVec3& p, const GVec3& q) { return {p.x - q.x, p.y - q.y, p.z - q.z}; }
  friend constexpr GVec3 operator-(const GVec3& p) { return {-p.x, -p.y, -p.z}; }
  friend constexpr GVec3 operator*(Golden s, const GVec3& p) { return {s * p.x, s * p.y, s * p.z}; }
  friend constexpr bool operator==(const GVec3&, const GVec3&) = default;
  // Lexicographic on (x.a, x.b, y.a, ...): a total order for sorting and std::map, not geometric.
  friend bool operator<(const GVec3& p, const GVec3& q);

  Golden dot(const GVec3& q) const { return x * q.x + y * q.y + z * q.z; }
  Golden norm2() const { return dot(*this); }
  bool is_zero() const { return x.is_zero() && y.is_zero() && z.is_zero(); }
  Eigen::Vector3d to_double() const { return {x.to_double(), y.to_double(), z.to_double()}; }
  // "xa xb ya yb za zb", vZome's vector form.
  std::string to_string() const;
};

struct GoldenHash {
  std::size_t operator()(const Golden& g) const noexcept;
};
struct GVec3Hash {
  std::size_t operator()(const GVec3& v) const noexcept;
};

}  // namespace zomefab
