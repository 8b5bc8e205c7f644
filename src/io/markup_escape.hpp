// Text put into XML or HTML attribute and element content: the five characters that would
// end or open markup, as entities. Shared by the plate 3MF's object settings and report.html.
#pragma once
#include <string>

namespace zomefab {

inline std::string markup_escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace zomefab
