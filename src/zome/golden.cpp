#include "zomefab/golden.hpp"

#include <charconv>
#include <cstdlib>
#include <tuple>

namespace zomefab {

Golden Golden::phi_pow(int k) {
  // φ^k = F(k-1) + F(k)·φ with Fibonacci numbers extended to negative k: F(-n) = (-1)^(n+1) F(n).
  Golden r{1, 0};
  const Golden step = k >= 0 ? Golden{0, 1} : Golden{-1, 1};  // φ or 1/φ = φ - 1
  for (int i = 0; i < (k >= 0 ? k : -k); ++i) r = r * step;
  return r;
}

int Golden::sign() const {
  // a + bφ = ((2a + b) + b√5) / 2. Sign of x + y√5 with x = 2a+b, y = b, exactly.
  const __int128 x = static_cast<__int128>(a) * 2 + b;
  const __int128 y = b;
  auto sgn = [](__int128 v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); };
  if (x >= 0 && y >= 0) return (x == 0 && y == 0) ? 0 : 1;
  if (x <= 0 && y <= 0) return -1;
  // Opposite signs: compare x² with 5y².
  const __int128 lhs = x * x, rhs = 5 * y * y;
  if (lhs == rhs) return 0;  // impossible for integers unless both zero, kept for safety
  return lhs > rhs ? sgn(x) : sgn(y);
}

std::optional<Golden> Golden::divide_exact(Golden d) const {
  // 1/(c+dφ) = (c+d - dφ) / N with N = c² + cd - d² (the field norm).
  const __int128 c = d.a, e = d.b;
  const __int128 norm = c * c + c * e - e * e;
  if (norm == 0) return std::nullopt;
  // (a+bφ)(c+e-eφ) = a(c+e) - beφ² ... expand with φ² = φ + 1:
  const __int128 A = a, B = b;
  const __int128 ra = A * (c + e) - B * e;          // rational part
  const __int128 rb = B * (c + e) - A * e - B * e;  // φ part
  if (ra % norm != 0 || rb % norm != 0) return std::nullopt;
  return Golden{static_cast<std::int64_t>(ra / norm), static_cast<std::int64_t>(rb / norm)};
}

std::string Golden::to_string() const { return std::to_string(a) + " " + std::to_string(b); }

namespace {
// Parses an integer or a fraction p/q that divides exactly.
std::optional<std::int64_t> parse_integer(std::string_view t) {
  std::int64_t num = 0, den = 1;
  const auto slash = t.find('/');
  std::string_view n = t.substr(0, slash);
  if (!n.empty() && n.front() == '+') n.remove_prefix(1);
  auto r = std::from_chars(n.data(), n.data() + n.size(), num);
  if (r.ec != std::errc() || r.ptr != n.data() + n.size() || n.empty()) return std::nullopt;
  if (slash != std::string_view::npos) {
    std::string_view d = t.substr(slash + 1);
    auto r2 = std::from_chars(d.data(), d.data() + d.size(), den);
    if (r2.ec != std::errc() || r2.ptr != d.data() + d.size() || den == 0) return std::nullopt;
    if (num % den != 0) return std::nullopt;
  }
  return num / den;
}
}  // namespace

std::optional<Golden> Golden::parse(std::string_view a_text, std::string_view b_text) {
  auto a = parse_integer(a_text);
  auto b = parse_integer(b_text);
  if (!a || !b) return std::nullopt;
  const Golden g{*a, *b};
  if (!g.within_file_bound()) return std::nullopt;  // text comes from files: bounded (golden.hpp)
  return g;
}

bool operator<(const GVec3& p, const GVec3& q) {
  return std::tie(p.x.a, p.x.b, p.y.a, p.y.b, p.z.a, p.z.b) < std::tie(q.x.a, q.x.b, q.y.a, q.y.b, q.z.a, q.z.b);
}

std::string GVec3::to_string() const { return x.to_string() + " " + y.to_string() + " " + z.to_string(); }

namespace {
inline std::size_t mix(std::size_t h, std::uint64_t v) {
  // splitmix64-style mixing; deterministic across runs and platforms.
  v += 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  v = (v ^ (v >> 30)) * 0xbf58476d1ce4e5b9ULL;
  v = (v ^ (v >> 27)) * 0x94d049bb133111ebULL;
  return h ^ (v ^ (v >> 31));
}
}  // namespace

std::size_t GoldenHash::operator()(const Golden& g) const noexcept {
  return mix(mix(0, static_cast<std::uint64_t>(g.a)), static_cast<std::uint64_t>(g.b));
}

std::size_t GVec3Hash::operator()(const GVec3& v) const noexcept {
  std::size_t h = 0;
  for (std::int64_t c : {v.x.a, v.x.b, v.y.a, v.y.b, v.z.a, v.z.b}) h = mix(h, static_cast<std::uint64_t>(c));
  return h;
}

}  // namespace zomefab
