#include "zomefab/frame.hpp"

#include <numeric>

namespace zomefab {

std::string Strut::part_name() const {
  auto p = find_part(color, size);
  return p ? p->name : "?";
}

int Frame::add_ball(const GVec3& p) {
  balls.push_back({p});
  return static_cast<int>(balls.size()) - 1;
}

std::optional<int> Frame::add_strut(int a, int b) {
  const auto m = match_strut(balls.at(static_cast<std::size_t>(b)).position - balls.at(static_cast<std::size_t>(a)).position);
  if (!m) return std::nullopt;
  struts.push_back({a, b, m->hole, hole(m->hole).opposite, m->part.color, m->part.size});
  return static_cast<int>(struts.size()) - 1;
}

std::map<std::string, int> Frame::part_counts() const {
  std::map<std::string, int> out;
  for (const Strut& s : struts) ++out[s.part_name()];
  return out;
}

int Frame::component_count() const {
  std::vector<int> parent(balls.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  int components = static_cast<int>(balls.size());
  for (const Strut& s : struts) {
    const int ra = find(s.ball_a), rb = find(s.ball_b);
    if (ra != rb) {
      parent[static_cast<std::size_t>(ra)] = rb;
      --components;
    }
  }
  return components;
}

std::vector<int> Frame::valence() const {
  std::vector<int> v(balls.size(), 0);
  for (const Strut& s : struts) {
    ++v[static_cast<std::size_t>(s.ball_a)];
    ++v[static_cast<std::size_t>(s.ball_b)];
  }
  return v;
}

}  // namespace zomefab
