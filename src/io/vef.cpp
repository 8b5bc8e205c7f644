// vZome Exchange Format 6, golden field: numbers (p,q) = q + p·φ, φ coefficient first.
// Format notes: ../shared/reference/vzome-formats.md.
#include <charconv>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "zomefab/zome_files.hpp"

namespace zomefab {

namespace {

Error vef_error(const std::string& message) { return make_error(ErrorCode::kFormat, "VEF file: " + message); }

// "(p,q)" -> q + p·φ
std::string vef_number(const Golden& g) { return "(" + std::to_string(g.b) + "," + std::to_string(g.a) + ")"; }

// A number: "(p,q)" meaning q + p·φ, or a plain integer / exact fraction meaning a rational.
std::optional<Golden> parse_number(std::string_view t) {
  if (!t.empty() && t.front() == '(') {
    if (t.size() < 5 || t.back() != ')') return std::nullopt;
    const std::string_view inner = t.substr(1, t.size() - 2);
    const auto comma = inner.find(',');
    if (comma == std::string_view::npos || inner.find(',', comma + 1) != std::string_view::npos) return std::nullopt;
    const auto p = Golden::parse(inner.substr(0, comma), "0");
    const auto q = Golden::parse(inner.substr(comma + 1), "0");
    if (!p || !q) return std::nullopt;
    return Golden{q->a, p->a};
  }
  return Golden::parse(t, "0");
}

class Tokens {
 public:
  explicit Tokens(const std::string& text) {
    std::istringstream in(text);
    std::string t;
    while (in >> t) tokens_.push_back(t);
  }
  bool done() const { return pos_ >= tokens_.size(); }
  const std::string* peek() const { return done() ? nullptr : &tokens_[pos_]; }
  const std::string* next() { return done() ? nullptr : &tokens_[pos_++]; }
  std::size_t position() const { return pos_; }

 private:
  std::vector<std::string> tokens_;
  std::size_t pos_ = 0;
};

Result<long long> read_count(Tokens& t, const std::string& what) {
  const std::string* s = t.next();
  if (!s) return vef_error("the file ends where the " + what + " was expected");
  long long v = 0;
  const auto r = std::from_chars(s->data(), s->data() + s->size(), v);
  if (r.ec != std::errc() || r.ptr != s->data() + s->size() || v < 0)
    return vef_error("the " + what + " is \"" + *s + "\", not a non-negative integer");
  return v;
}

}  // namespace

std::string vef_document(const Frame& frame) {
  std::string out = "vZome VEF 6 field golden\n\n";
  out += std::to_string(frame.balls.size()) + "\n";
  for (const Ball& b : frame.balls) {
    const GVec3& p = b.position;
    out += "(0,1) " + vef_number(p.x) + " " + vef_number(p.y) + " " + vef_number(p.z) + "\n";
  }
  out += "\n" + std::to_string(frame.struts.size()) + "\n";
  for (const Strut& s : frame.struts) out += std::to_string(s.ball_a) + " " + std::to_string(s.ball_b) + "\n";
  out += "\n0\n\n";  // no faces
  out += std::to_string(frame.balls.size()) + "\n";
  for (std::size_t i = 0; i < frame.balls.size(); ++i) out += std::to_string(i) + (i % 16 == 15 ? "\n" : " ");
  if (!frame.balls.empty() && frame.balls.size() % 16 != 0) out.back() = '\n';
  return out;
}

Result<ParsedZome> parse_vef(const std::string& text) {
  Tokens t(text);
  {
    const std::string* a = t.next();
    const std::string* b = t.next();
    if (!a || !b || *a != "vZome" || *b != "VEF") return vef_error("it does not start with \"vZome VEF\"");
    auto version = read_count(t, "format version");
    if (!version) return version.error();
    const std::string* f = t.peek();
    if (f && *f == "field") {
      t.next();
      const std::string* name = t.next();
      if (!name) return vef_error("the file ends after \"field\"");
      if (*name != "golden") return vef_error("field \"" + *name + "\" is not supported (only golden)");
    } else if (*version >= 5) {
      return vef_error("no \"field golden\" after the version");
    }
  }
  auto nv = read_count(t, "vertex count");
  if (!nv) return nv.error();
  std::vector<GVec3> vertices;
  vertices.reserve(static_cast<std::size_t>(std::min<long long>(*nv, 1'000'000)));
  for (long long i = 0; i < *nv; ++i) {
    Golden c[4];
    for (int k = 0; k < 4; ++k) {
      const std::string* s = t.next();
      if (!s) return vef_error("the file ends inside vertex " + std::to_string(i) + " of " + std::to_string(*nv));
      auto g = parse_number(*s);
      if (!g)
        return vef_error("vertex " + std::to_string(i) + " coordinate \"" + *s +
                         "\" is not (p,q) with integers p, q, or an integer");
      c[k] = *g;
    }
    vertices.push_back(GVec3{c[1], c[2], c[3]});  // W (c[0]) is dropped, as vZome does
  }
  const auto vertex_index = [&](const std::string& what) -> Result<int> {
    auto v = read_count(t, what);
    if (!v) return v.error();
    if (*v >= *nv)
      return vef_error(what + " " + std::to_string(*v) + " is out of range (there are " + std::to_string(*nv) +
                       " vertices)");
    return static_cast<int>(*v);
  };

  ParsedZome out;
  auto ne = read_count(t, "edge count");
  if (!ne) return ne.error();
  for (long long i = 0; i < *ne; ++i) {
    auto a = vertex_index("vertex index of edge " + std::to_string(i));
    if (!a) return a.error();
    auto b = vertex_index("vertex index of edge " + std::to_string(i));
    if (!b) return b.error();
    if (*a == *b) return vef_error("edge " + std::to_string(i) + " joins vertex " + std::to_string(*a) + " to itself");
    out.struts.emplace_back(vertices[static_cast<std::size_t>(*a)], vertices[static_cast<std::size_t>(*b)]);
  }

  bool balls_listed = false;
  if (!t.done()) {
    auto nf = read_count(t, "face count");
    if (!nf) return nf.error();
    for (long long i = 0; i < *nf; ++i) {
      auto k = read_count(t, "corner count of face " + std::to_string(i));
      if (!k) return k.error();
      for (long long j = 0; j < *k; ++j) {
        auto v = vertex_index("vertex index of face " + std::to_string(i));
        if (!v) return v.error();
      }
    }
    if (!t.done()) {
      auto nb = read_count(t, "ball count");
      if (!nb) return nb.error();
      balls_listed = true;
      std::vector<bool> seen(vertices.size(), false);
      for (long long i = 0; i < *nb; ++i) {
        auto v = vertex_index("ball " + std::to_string(i) + " vertex index");
        if (!v) return v.error();
        if (seen[static_cast<std::size_t>(*v)]) continue;
        seen[static_cast<std::size_t>(*v)] = true;
        out.balls.push_back(vertices[static_cast<std::size_t>(*v)]);
      }
      if (!t.done()) return vef_error("unexpected text \"" + *t.peek() + "\" after the ball section");
    }
  }
  if (!balls_listed) out.balls = vertices;  // no ball section: every vertex is a ball
  return out;
}

}  // namespace zomefab
