// .vZome writer and a small replaying reader (ShowPoint, JoinPointPair, StrutCreation,
// SelectManifestation + Delete). Format notes: ../shared/reference/vzome-formats.md.
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "zomefab/zome_files.hpp"

namespace zomefab {

namespace {

// vZome's StrutCreation index -> Direction.getAxis(PLUS, index).normal(), doubled so that the
// blue halves are integers (xa xb ya yb za zb). From ../shared/reference/vzome-axes.csv.
// blue, indices 0..59
constexpr std::array<std::array<std::int8_t, 6>, 60> kTwiceBlue = {{
    {2, 0, 0, 0, 0, 0},  // 0
    {0, 0, 2, 0, 0, 0},  // 1
    {0, 0, 0, 0, 2, 0},  // 2
    {0, 1, -1, 1, -1, 0},  // 3
    {-1, 0, 0, 1, -1, 1},  // 4
    {-1, 1, -1, 0, 0, 1},  // 5
    {1, 0, 0, 1, 1, -1},  // 6
    {1, -1, 1, 0, 0, 1},  // 7
    {0, 1, 1, -1, 1, 0},  // 8
    {1, 0, 0, 1, -1, 1},  // 9
    {-1, 1, 1, 0, 0, 1},  // 10
    {0, 1, -1, 1, 1, 0},  // 11
    {0, 1, -1, 1, 1, 0},  // 12
    {1, 0, 0, 1, -1, 1},  // 13
    {-1, 1, 1, 0, 0, 1},  // 14
    {2, 0, 0, 0, 0, 0},  // 15
    {0, 0, -2, 0, 0, 0},  // 16
    {0, 0, 0, 0, -2, 0},  // 17
    {0, 1, 1, -1, 1, 0},  // 18
    {-1, 0, 0, -1, 1, -1},  // 19
    {-1, 1, 1, 0, 0, -1},  // 20
    {1, 0, 0, -1, -1, 1},  // 21
    {1, -1, -1, 0, 0, -1},  // 22
    {0, 1, -1, 1, -1, 0},  // 23
    {1, 0, 0, -1, 1, -1},  // 24
    {-1, 1, -1, 0, 0, -1},  // 25
    {0, 1, 1, -1, -1, 0},  // 26
    {0, 1, 1, -1, -1, 0},  // 27
    {1, 0, 0, -1, 1, -1},  // 28
    {-1, 1, -1, 0, 0, -1},  // 29
    {-2, 0, 0, 0, 0, 0},  // 30
    {0, 0, -2, 0, 0, 0},  // 31
    {0, 0, 0, 0, 2, 0},  // 32
    {0, -1, 1, -1, -1, 0},  // 33
    {1, 0, 0, -1, -1, 1},  // 34
    {1, -1, 1, 0, 0, 1},  // 35
    {-1, 0, 0, -1, 1, -1},  // 36
    {-1, 1, -1, 0, 0, 1},  // 37
    {0, -1, -1, 1, 1, 0},  // 38
    {-1, 0, 0, -1, -1, 1},  // 39
    {1, -1, -1, 0, 0, 1},  // 40
    {0, -1, 1, -1, 1, 0},  // 41
    {0, -1, 1, -1, 1, 0},  // 42
    {-1, 0, 0, -1, -1, 1},  // 43
    {1, -1, -1, 0, 0, 1},  // 44
    {-2, 0, 0, 0, 0, 0},  // 45
    {0, 0, 2, 0, 0, 0},  // 46
    {0, 0, 0, 0, -2, 0},  // 47
    {0, -1, -1, 1, 1, 0},  // 48
    {1, 0, 0, 1, 1, -1},  // 49
    {1, -1, -1, 0, 0, -1},  // 50
    {-1, 0, 0, 1, -1, 1},  // 51
    {-1, 1, 1, 0, 0, -1},  // 52
    {0, -1, 1, -1, -1, 0},  // 53
    {-1, 0, 0, 1, 1, -1},  // 54
    {1, -1, 1, 0, 0, -1},  // 55
    {0, -1, -1, 1, -1, 0},  // 56
    {0, -1, -1, 1, -1, 0},  // 57
    {-1, 0, 0, 1, 1, -1},  // 58
    {1, -1, 1, 0, 0, -1},  // 59
}};
// yellow, indices 0..59
constexpr std::array<std::array<std::int8_t, 6>, 60> kTwiceYellow = {{
    {2, 2, 0, 0, -2, 0},  // 0
    {-2, 0, 2, 2, 0, 0},  // 1
    {0, 0, -2, 0, 2, 2},  // 2
    {0, 2, 0, 2, 0, -2},  // 3
    {0, -2, 0, 2, 0, 2},  // 4
    {0, 2, 0, -2, 0, 2},  // 5
    {2, 0, 2, 2, 0, 0},  // 6
    {0, 0, 2, 0, 2, 2},  // 7
    {2, 2, 0, 0, 2, 0},  // 8
    {0, 2, 0, 2, 0, 2},  // 9
    {0, 2, 0, 2, 0, 2},  // 10
    {0, 2, 0, 2, 0, 2},  // 11
    {2, 2, 0, 0, 2, 0},  // 12
    {2, 0, 2, 2, 0, 0},  // 13
    {0, 0, 2, 0, 2, 2},  // 14
    {2, 2, 0, 0, 2, 0},  // 15
    {-2, 0, -2, -2, 0, 0},  // 16
    {0, 0, 2, 0, -2, -2},  // 17
    {0, 2, 0, -2, 0, 2},  // 18
    {0, -2, 0, -2, 0, -2},  // 19
    {0, 2, 0, 2, 0, -2},  // 20
    {2, 0, -2, -2, 0, 0},  // 21
    {0, 0, -2, 0, -2, -2},  // 22
    {2, 2, 0, 0, -2, 0},  // 23
    {0, 2, 0, -2, 0, -2},  // 24
    {0, 2, 0, -2, 0, -2},  // 25
    {0, 2, 0, -2, 0, -2},  // 26
    {2, 2, 0, 0, -2, 0},  // 27
    {2, 0, -2, -2, 0, 0},  // 28
    {0, 0, -2, 0, -2, -2},  // 29
    {-2, -2, 0, 0, -2, 0},  // 30
    {2, 0, -2, -2, 0, 0},  // 31
    {0, 0, 2, 0, 2, 2},  // 32
    {0, -2, 0, -2, 0, -2},  // 33
    {0, 2, 0, -2, 0, 2},  // 34
    {0, -2, 0, 2, 0, 2},  // 35
    {-2, 0, -2, -2, 0, 0},  // 36
    {0, 0, -2, 0, 2, 2},  // 37
    {-2, -2, 0, 0, 2, 0},  // 38
    {0, -2, 0, -2, 0, 2},  // 39
    {0, -2, 0, -2, 0, 2},  // 40
    {0, -2, 0, -2, 0, 2},  // 41
    {-2, -2, 0, 0, 2, 0},  // 42
    {-2, 0, -2, -2, 0, 0},  // 43
    {0, 0, -2, 0, 2, 2},  // 44
    {-2, -2, 0, 0, 2, 0},  // 45
    {2, 0, 2, 2, 0, 0},  // 46
    {0, 0, -2, 0, -2, -2},  // 47
    {0, -2, 0, 2, 0, 2},  // 48
    {0, 2, 0, 2, 0, -2},  // 49
    {0, -2, 0, -2, 0, -2},  // 50
    {-2, 0, 2, 2, 0, 0},  // 51
    {0, 0, 2, 0, -2, -2},  // 52
    {-2, -2, 0, 0, -2, 0},  // 53
    {0, -2, 0, 2, 0, -2},  // 54
    {0, -2, 0, 2, 0, -2},  // 55
    {0, -2, 0, 2, 0, -2},  // 56
    {-2, -2, 0, 0, -2, 0},  // 57
    {-2, 0, 2, 2, 0, 0},  // 58
    {0, 0, 2, 0, -2, -2},  // 59
}};
// red, indices 0..59
constexpr std::array<std::array<std::int8_t, 6>, 60> kTwiceRed = {{
    {0, 2, 2, 0, 0, 0},  // 0
    {0, 0, 0, 2, 2, 0},  // 1
    {2, 0, 0, 0, 0, 2},  // 2
    {0, 2, 2, 0, 0, 0},  // 3
    {0, 0, 0, 2, 2, 0},  // 4
    {2, 0, 0, 0, 0, 2},  // 5
    {0, 2, 2, 0, 0, 0},  // 6
    {0, 0, 0, 2, 2, 0},  // 7
    {2, 0, 0, 0, 0, 2},  // 8
    {0, 2, 2, 0, 0, 0},  // 9
    {0, 0, 0, 2, 2, 0},  // 10
    {2, 0, 0, 0, 0, 2},  // 11
    {0, 2, 2, 0, 0, 0},  // 12
    {0, 0, 0, 2, 2, 0},  // 13
    {2, 0, 0, 0, 0, 2},  // 14
    {0, 2, -2, 0, 0, 0},  // 15
    {0, 0, 0, -2, -2, 0},  // 16
    {2, 0, 0, 0, 0, -2},  // 17
    {0, 2, -2, 0, 0, 0},  // 18
    {0, 0, 0, -2, -2, 0},  // 19
    {2, 0, 0, 0, 0, -2},  // 20
    {0, 2, -2, 0, 0, 0},  // 21
    {0, 0, 0, -2, -2, 0},  // 22
    {2, 0, 0, 0, 0, -2},  // 23
    {0, 2, -2, 0, 0, 0},  // 24
    {0, 0, 0, -2, -2, 0},  // 25
    {2, 0, 0, 0, 0, -2},  // 26
    {0, 2, -2, 0, 0, 0},  // 27
    {0, 0, 0, -2, -2, 0},  // 28
    {2, 0, 0, 0, 0, -2},  // 29
    {0, -2, -2, 0, 0, 0},  // 30
    {0, 0, 0, -2, 2, 0},  // 31
    {-2, 0, 0, 0, 0, 2},  // 32
    {0, -2, -2, 0, 0, 0},  // 33
    {0, 0, 0, -2, 2, 0},  // 34
    {-2, 0, 0, 0, 0, 2},  // 35
    {0, -2, -2, 0, 0, 0},  // 36
    {0, 0, 0, -2, 2, 0},  // 37
    {-2, 0, 0, 0, 0, 2},  // 38
    {0, -2, -2, 0, 0, 0},  // 39
    {0, 0, 0, -2, 2, 0},  // 40
    {-2, 0, 0, 0, 0, 2},  // 41
    {0, -2, -2, 0, 0, 0},  // 42
    {0, 0, 0, -2, 2, 0},  // 43
    {-2, 0, 0, 0, 0, 2},  // 44
    {0, -2, 2, 0, 0, 0},  // 45
    {0, 0, 0, 2, -2, 0},  // 46
    {-2, 0, 0, 0, 0, -2},  // 47
    {0, -2, 2, 0, 0, 0},  // 48
    {0, 0, 0, 2, -2, 0},  // 49
    {-2, 0, 0, 0, 0, -2},  // 50
    {0, -2, 2, 0, 0, 0},  // 51
    {0, 0, 0, 2, -2, 0},  // 52
    {-2, 0, 0, 0, 0, -2},  // 53
    {0, -2, 2, 0, 0, 0},  // 54
    {0, 0, 0, 2, -2, 0},  // 55
    {-2, 0, 0, 0, 0, -2},  // 56
    {0, -2, 2, 0, 0, 0},  // 57
    {0, 0, 0, 2, -2, 0},  // 58
    {-2, 0, 0, 0, 0, -2},  // 59
}};

constexpr const char* kNamespace = "http://xml.vzome.com/vZome/4.0.0/";

Error format_error(const std::string& message) { return make_error(ErrorCode::kFormat, "vZome file: " + message); }

std::vector<std::string> split_tokens(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream in{std::string(text)};
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

std::optional<GVec3> parse_vector(std::string_view text) {
  const auto t = split_tokens(text);
  if (t.size() != 6) return std::nullopt;
  auto x = Golden::parse(t[0], t[1]);
  auto y = Golden::parse(t[2], t[3]);
  auto z = Golden::parse(t[4], t[5]);
  if (!x || !y || !z) return std::nullopt;
  return GVec3{*x, *y, *z};
}

// The replayed model: balls in creation order (no duplicates), struts as end-point pairs.
struct Model {
  std::vector<GVec3> balls;
  std::vector<std::pair<GVec3, GVec3>> struts;
  std::vector<GVec3> selection;
  std::set<GVec3> ball_set;
  std::set<std::pair<GVec3, GVec3>> strut_set;  // (min, max) end points

  bool has_ball(const GVec3& p) const { return ball_set.count(p) != 0; }
  void add_ball(const GVec3& p) {
    if (ball_set.insert(p).second) balls.push_back(p);
  }
  void remove_ball(const GVec3& p) {
    if (ball_set.erase(p) != 0) balls.erase(std::find(balls.begin(), balls.end(), p));
  }
  void add_strut(const GVec3& a, const GVec3& b) {
    // Joining the same two points again makes no second strut.
    if (strut_set.insert(b < a ? std::pair{b, a} : std::pair{a, b}).second) struts.emplace_back(a, b);
  }
};

std::string where(const pugi::xml_node& n, int edit) {
  return "edit " + std::to_string(edit) + " <" + n.name() + ">";
}

Result<GVec3> vector_attribute(const pugi::xml_node& n, const char* name, int edit) {
  const pugi::xml_attribute a = n.attribute(name);
  if (!a) return format_error(where(n, edit) + " has no '" + name + "' attribute");
  auto v = parse_vector(a.value());
  if (!v)
    return format_error(where(n, edit) + " " + name + "=\"" + a.value() +
                        "\" is not six integers 'xa xb ya yb za zb' of the golden lattice");
  return *v;
}

Status strut_creation(const pugi::xml_node& n, int edit, Model& model) {
  auto anchor = vector_attribute(n, "anchor", edit);
  if (!anchor) return anchor.error();
  if (!model.has_ball(*anchor))
    return format_error(where(n, edit) + " anchor " + anchor->to_string() + " is not a ball of the model");
  const std::string dir = n.attribute("dir") ? n.attribute("dir").value() : "blue";
  const std::array<std::array<std::int8_t, 6>, 60>* table = nullptr;
  if (dir == "blue") table = &kTwiceBlue;
  else if (dir == "yellow") table = &kTwiceYellow;
  else if (dir == "red") table = &kTwiceRed;
  else return format_error(where(n, edit) + " dir=\"" + dir + "\" is not supported (blue, yellow or red)");
  const pugi::xml_attribute index_attr = n.attribute("index");
  if (!index_attr) return format_error(where(n, edit) + " has no 'index' attribute");
  int index = -1;
  {
    const std::string s = index_attr.value();
    std::size_t used = 0;
    try {
      index = std::stoi(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size() || index < 0 || index >= 60)
      return format_error(where(n, edit) + " index=\"" + s + "\" is not an integer 0..59");
  }
  const pugi::xml_attribute len_attr = n.attribute("len");
  if (!len_attr) return format_error(where(n, edit) + " has no 'len' attribute");
  const auto lt = split_tokens(len_attr.value());
  std::optional<Golden> len = lt.size() == 2 ? Golden::parse(lt[0], lt[1]) : std::nullopt;
  if (!len) return format_error(where(n, edit) + " len=\"" + len_attr.value() + "\" is not two integers 'a b'");
  const std::string sense = n.attribute("sense") ? n.attribute("sense").value() : "plus";
  if (sense != "plus" && sense != "minus")
    return format_error(where(n, edit) + " sense=\"" + sense + "\" is neither plus nor minus");
  const auto& row = (*table)[static_cast<std::size_t>(index)];
  GVec3 normal2{{row[0], row[1]}, {row[2], row[3]}, {row[4], row[5]}};
  if (sense == "minus") normal2 = -normal2;
  // 2·end = 2·anchor + len · (2·normal); the end must be integral.
  const GVec3 end2 = Golden{2, 0} * *anchor + *len * normal2;
  for (const Golden* g : {&end2.x, &end2.y, &end2.z})
    if (g->a % 2 != 0 || g->b % 2 != 0)
      return format_error(where(n, edit) + " ends off the integer golden lattice (" + dir + " index " +
                          std::to_string(index) + ", len " + len->to_string() + ")");
  auto half = [](Golden g) { return Golden{g.a / 2, g.b / 2}; };
  const GVec3 end{half(end2.x), half(end2.y), half(end2.z)};
  if (end == *anchor) return format_error(where(n, edit) + " has zero length");
  if (!end.x.within_file_bound() || !end.y.within_file_bound() || !end.z.within_file_bound())
    return format_error(where(n, edit) + " ends outside ±" + std::to_string(kMaxFileCoordinate) + " lattice units (no frame reaches that far)");
  model.add_ball(end);
  model.add_strut(*anchor, end);
  return {};
}

}  // namespace

std::string vzome_document(const Frame& frame) {
  std::vector<std::string> edits;
  edits.reserve(frame.balls.size() + frame.struts.size() + 2);
  bool origin_ball = false;
  for (const Ball& b : frame.balls) {
    if (b.position.is_zero()) origin_ball = true;
    edits.push_back("<ShowPoint point=\"" + b.position.to_string() + "\"/>");
  }
  for (const Strut& s : frame.struts) {
    const GVec3& a = frame.balls.at(static_cast<std::size_t>(s.ball_a)).position;
    const GVec3& b = frame.balls.at(static_cast<std::size_t>(s.ball_b)).position;
    edits.push_back("<JoinPointPair start=\"" + a.to_string() + "\" end=\"" + b.to_string() + "\"/>");
  }
  if (!origin_ball) {
    edits.push_back("<SelectManifestation point=\"0 0 0 0 0 0\"/>");
    edits.push_back("<Delete/>");
  }
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<vzome:vZome xmlns:vzome=\"" + std::string(kNamespace) + "\" field=\"golden\">\n";
  out += "  <EditHistory editNumber=\"" + std::to_string(edits.size()) + "\">\n";
  for (const std::string& e : edits) out += "    " + e + "\n";
  out += "  </EditHistory>\n";
  out += "</vzome:vZome>\n";
  return out;
}

Result<ParsedZome> parse_vzome(const std::string& xml) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed)
    return format_error(std::string("not well-formed XML: ") + parsed.description() + " at offset " +
                        std::to_string(parsed.offset));
  const pugi::xml_node root = doc.document_element();
  const std::string root_name = root.name();
  if (root_name != "vzome:vZome" && root_name != "vZome")
    return format_error("the root element is <" + root_name + ">, expected <vzome:vZome>");
  if (const pugi::xml_attribute field = root.attribute("field"); field && std::string(field.value()) != "golden")
    return format_error(std::string("field \"") + field.value() + "\" is not supported (only golden)");
  const pugi::xml_node history = root.child("EditHistory");
  if (!history) return format_error("no <EditHistory> element");

  std::vector<pugi::xml_node> edits;
  for (pugi::xml_node n = history.first_child(); n; n = n.next_sibling())
    if (n.type() == pugi::node_element) edits.push_back(n);
  std::size_t replay = edits.size();
  if (const pugi::xml_attribute en = history.attribute("editNumber")) {
    const std::string s = en.value();
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size() || v < 0)
      return format_error("editNumber=\"" + s + "\" is not a non-negative integer");
    replay = std::min(replay, static_cast<std::size_t>(v));
  }

  Model model;
  model.add_ball(GVec3{});  // every vZome document starts with a ball at the origin
  for (std::size_t i = 0; i < replay; ++i) {
    const pugi::xml_node n = edits[i];
    const int edit = static_cast<int>(i) + 1;
    const std::string name = n.name();
    if (name == "ShowPoint") {
      auto p = vector_attribute(n, "point", edit);
      if (!p) return p.error();
      model.add_ball(*p);
    } else if (name == "JoinPointPair") {
      auto a = vector_attribute(n, "start", edit);
      if (!a) return a.error();
      auto b = vector_attribute(n, "end", edit);
      if (!b) return b.error();
      if (*a == *b) return format_error(where(n, edit) + " joins a point to itself");
      model.add_strut(*a, *b);
    } else if (name == "StrutCreation") {
      if (Status s = strut_creation(n, edit, model); !s) return s.error();
    } else if (name == "SelectManifestation") {
      auto p = vector_attribute(n, "point", edit);
      if (!p) return format_error(where(n, edit) + " selects something other than a point (only point=\"...\" is supported)");
      if (!model.has_ball(*p)) return format_error(where(n, edit) + " selects " + p->to_string() + ", which is not a ball");
      if (std::find(model.selection.begin(), model.selection.end(), *p) == model.selection.end())
        model.selection.push_back(*p);
    } else if (name == "DeselectAll") {
      model.selection.clear();
    } else if (name == "Delete") {
      for (const GVec3& p : model.selection) model.remove_ball(p);
      model.selection.clear();
    } else {
      return format_error(where(n, edit) + " is not supported (ShowPoint, JoinPointPair, StrutCreation, "
                          "SelectManifestation, DeselectAll, Delete)");
    }
  }
  return ParsedZome{std::move(model.balls), std::move(model.struts)};
}

}  // namespace zomefab
