#include "zomefab/frame.hpp"

#include <algorithm>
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

std::vector<int> Frame::ball_components() const {
  std::vector<int> parent(balls.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const Strut& s : struts) parent[static_cast<std::size_t>(find(s.ball_a))] = find(s.ball_b);
  std::vector<int> id(balls.size(), -1), out(balls.size());
  int next = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    int& c = id[static_cast<std::size_t>(find(static_cast<int>(i)))];
    if (c < 0) c = next++;
    out[i] = c;
  }
  return out;
}

int Frame::component_count() const {
  const std::vector<int> c = ball_components();
  return c.empty() ? 0 : *std::max_element(c.begin(), c.end()) + 1;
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
