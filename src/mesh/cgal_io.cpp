// Reading meshes with CGAL's polygon-soup readers (OFF is read here: read_off). The only CGAL
// translation unit of mesh intake.
// Files are checked with plain C++ first (readable, header counts consistent with the file size)
// so that CGAL never sees a file that could make it allocate wildly or loop for long.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <fmt/format.h>

#include "zomefab/mesh.hpp"

namespace zomefab {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

struct Soup {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
};

// Silences std::cerr / std::cout while a CGAL reader runs (they print warnings on bad input).
// The streams are process-wide, so the swap is held under one lock: readers on several threads
// take turns through the silenced part instead of restoring each other's buffers.
std::recursive_mutex& silence_lock() {
  static std::recursive_mutex m;
  return m;
}

class Silence {
 public:
  Silence() : lock_(silence_lock()), err_(std::cerr.rdbuf(&null_)), out_(std::cout.rdbuf(&null_)) {}
  ~Silence() {
    std::cerr.rdbuf(err_);
    std::cout.rdbuf(out_);
  }
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

 private:
  std::lock_guard<std::recursive_mutex> lock_;
  struct NullBuf : std::streambuf {
    int overflow(int c) override { return traits_type::not_eof(c); }
  } null_;
  std::streambuf* err_;
  std::streambuf* out_;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Error format_error(const std::filesystem::path& path, const std::string& what) {
  return make_error(ErrorCode::kFormat, fmt::format("{}: {}", path.string(), what));
}

// ---- STL ---------------------------------------------------------------------------------

Result<Soup> read_stl(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, std::min<std::uintmax_t>(size, 84));
  std::size_t first = 0;
  while (first < 84 && first < size && std::isspace(static_cast<unsigned char>(header[first]))) ++first;
  // "solid" must fit in the 84 bytes read: after 80 or more blanks memcmp read past the header
  // (ASan: stack-buffer-overflow, fuzz/fuzz_mesh_stl_ascii and fuzz_mesh_stl_binary).
  const bool says_solid = size >= first + 5 && first + 5 <= sizeof header && std::memcmp(header + first, "solid", 5) == 0;

  bool binary_size_matches = false;
  std::uint32_t count = 0;
  if (size >= 84) {
    std::memcpy(&count, header + 80, 4);  // little-endian on every platform we build for
    binary_size_matches = size == 84 + 50 * static_cast<std::uintmax_t>(count);
  }
  Soup soup;
  if (binary_size_matches && !says_solid) {
    // Refuse non-finite coordinates here: the reader merges points through an ordered map.
    std::vector<char> data(static_cast<std::size_t>(size - 84));
    in.read(data.data(), static_cast<std::streamsize>(data.size()));
    if (!in) return make_error(ErrorCode::kIo, fmt::format("{}: read error", path.string()));
    for (std::uint32_t t = 0; t < count; ++t)
      for (int k = 0; k < 9; ++k) {
        float f;
        std::memcpy(&f, data.data() + 50 * static_cast<std::size_t>(t) + 12 + 4 * k, 4);
        if (!std::isfinite(f))
          return make_error(ErrorCode::kInvalidMesh,
                            fmt::format("{}: triangle {} has a NaN or infinite coordinate; fix or re-export the file",
                                        path.string(), t));
      }
    in.clear();
    in.seekg(0);
    Silence quiet;
    if (!CGAL::IO::internal::parse_binary_STL(in, soup.points, soup.polygons, false))
      return format_error(path, "unreadable binary STL");
  } else if (says_solid) {
    in.clear();
    in.seekg(0);
    bool ok;
    {
      Silence quiet;
      ok = CGAL::IO::internal::parse_ASCII_STL(in, soup.points, soup.polygons, false);
    }
    if (!ok) {
      if (!binary_size_matches) return format_error(path, "not a valid ASCII STL (and not a binary STL either)");
      // A binary STL whose header happens to start with "solid".
      soup = Soup{};
      in.clear();
      in.seekg(0);
      Silence quiet;
      if (!CGAL::IO::internal::parse_binary_STL(in, soup.points, soup.polygons, false))
        return format_error(path, "unreadable STL");
      for (const Point& p : soup.points)
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
          return make_error(ErrorCode::kInvalidMesh,
                            fmt::format("{}: NaN or infinite coordinate; fix or re-export the file", path.string()));
    }
  } else {
    if (size < 84) return format_error(path, fmt::format("truncated or not a binary STL ({} bytes)", size));
    return format_error(path, fmt::format("truncated or not a binary STL (header says {} triangles = {} bytes, "
                                          "file has {} bytes)",
                                          count, 84 + 50 * static_cast<std::uintmax_t>(count), size));
  }
  // STL stores every corner separately; join coincident ones.
  for (const Point& p : soup.points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      return make_error(ErrorCode::kInvalidMesh,
                        fmt::format("{}: NaN or infinite coordinate; fix or re-export the file", path.string()));
  CGAL::Polygon_mesh_processing::merge_duplicate_points_in_polygon_soup(soup.points, soup.polygons);
  return soup;
}

// ---- PLY ---------------------------------------------------------------------------------

// The header must be sane and its element counts must fit in the file (each item takes at
// least one byte), so that a corrupt count cannot make the reader run for long. So must every
// list's count (CGAL's reader resizes a list to its count before reading it: a 497-byte ASCII
// PLY whose face said 1,172,321,806 indices made it allocate 4.7 GB, fuzz/fuzz_mesh_ply).
Status check_ply_header(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t header_bytes = 0;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) return format_error(path, "not a PLY file");
  header_bytes += line.size() + 1;
  std::uintmax_t items = 0;
  bool ended = false, any_element = false;
  // What the lists' check needs: the format (line 2, where CGAL reads it), and each element's
  // count and properties (bytes of the list's count, or 0 for a scalar; bytes of a value; -1 for
  // a type CGAL does not know).
  std::string format;
  struct Property {
    int count_bytes, value_bytes;
  };
  std::vector<std::pair<std::uintmax_t, std::vector<Property>>> elements;
  const auto bytes_of = [](const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return -1;
  };
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    header_bytes += line.size() + 1;
    if (header_bytes > (1u << 20)) break;
    std::istringstream iss(line);
    std::string word;
    iss >> word;
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (line_number == 2 && word == "format") iss >> format;
    // CGAL's reader adds a property to the last element read: before any, it took back() of an
    // empty vector (UBSan, fuzz/fuzz_mesh_ply).
    if (word == "property" && !any_element) return format_error(path, "PLY header has a property before any element");
    if (word == "property") {
      std::string type, count_type, value_type;
      iss >> type;
      if (type == "list") {
        iss >> count_type >> value_type;
        elements.back().second.push_back({bytes_of(count_type), bytes_of(value_type)});
      } else {
        elements.back().second.push_back({0, bytes_of(type)});
      }
    }
    if (word == "element") {
      any_element = true;
      std::string name;
      long long n = -1;
      if (!(iss >> name >> n) || n < 0) return format_error(path, "bad PLY element line: " + line.substr(0, 80));
      items += static_cast<std::uintmax_t>(n);
      elements.push_back({static_cast<std::uintmax_t>(n), {}});
    }
  }
  if (!ended) return format_error(path, "PLY header has no end_header");
  if (items > size) return format_error(path, "PLY header counts exceed the file size (truncated?)");
  // The lists' counts, read as CGAL reads them. The data must be what the header says (numbers,
  // as many as it says): CGAL reads on past a bad number or a type it does not know, so a list's
  // count found beyond it could be anything.
  const bool ascii = format == "ascii", big_endian = format == "binary_big_endian";
  const auto ends_early = [&] { return format_error(path, "PLY data ends before the header's counts (truncated?)"); };
  const auto too_long = [&](long double n) {
    return format_error(path, fmt::format("a PLY list count of {:.0f} in a file of {} bytes (corrupt?)", n, size));
  };
  for (const auto& [count, properties] : elements)
    for (std::uintmax_t i = 0; i < count; ++i)
      for (const Property& p : properties) {
        if (p.value_bytes < 0 || p.count_bytes < 0) return format_error(path, "PLY header has a property of an unknown type");
        if (ascii) {
          std::string token;
          long double n = 0;
          const auto number = [&] {
            char* end = nullptr;
            if (!(in >> token)) return false;
            n = std::strtold(token.c_str(), &end);
            return end == token.c_str() + token.size();
          };
          const auto bad_value = [&] {
            return in ? format_error(path, "PLY data has a value that is not a number") : ends_early();
          };
          if (!number()) return bad_value();
          if (p.count_bytes == 0) continue;
          // (A negative count is read into CGAL's unsigned count type as a huge one.)
          if (n < 0 || n > static_cast<long double>(size)) return too_long(n);
          for (long long k = 0, values = static_cast<long long>(n); k < values; ++k)
            if (!number()) return bad_value();
        } else {
          unsigned char b[8] = {};
          if (p.count_bytes == 0) {
            if (!in.ignore(p.value_bytes) || in.gcount() != p.value_bytes) return ends_early();
            continue;
          }
          if (!in.read(reinterpret_cast<char*>(b), p.count_bytes)) return ends_early();
          // The count as an unsigned number (a negative signed one is larger still).
          std::uintmax_t n = 0;
          for (int k = 0; k < p.count_bytes; ++k) n |= std::uintmax_t{b[big_endian ? p.count_bytes - 1 - k : k]} << (8 * k);
          if (n > size) return too_long(static_cast<long double>(n));
          const auto skip = static_cast<std::streamsize>(n * static_cast<std::uintmax_t>(p.value_bytes));
          if (!in.ignore(skip) || in.gcount() != skip) return ends_early();
        }
      }
  return {};
}

// ---- OFF ---------------------------------------------------------------------------------

// Checks that the vertex and face counts of an ASCII OFF fit in the file.
Status check_off_header(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> tokens;
  std::string line;
  std::size_t lines = 0;
  while (tokens.size() < 4 && std::getline(in, line) && ++lines < 10000) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream iss(line);
    std::string tok;
    while (tokens.size() < 4 && iss >> tok) tokens.push_back(tok);
  }
  if (tokens.empty()) return format_error(path, "empty OFF file");
  std::size_t first = 0;
  const std::string& kw = tokens[0];
  if (kw.size() >= 3 && kw.compare(kw.size() - 3, 3, "OFF") == 0) {
    if (kw.find('n') != std::string::npos || kw.find('4') != std::string::npos) return {};  // rare variants
    first = 1;
  }
  if (tokens.size() < first + 3) return format_error(path, "not an OFF file (no vertex and face counts)");
  if (tokens[first] == "BINARY") return {};
  long long nv = -1, nf = -1;
  try {
    std::size_t used = 0;
    nv = std::stoll(tokens[first], &used);
    if (used != tokens[first].size()) nv = -1;
    nf = std::stoll(tokens[first + 1], &used);
    if (used != tokens[first + 1].size()) nf = -1;
  } catch (...) {
    nv = nf = -1;
  }
  if (nv < 0 || nf < 0) return format_error(path, "not an OFF file (bad vertex and face counts)");
  // At least "x y z\n" (6 bytes) per vertex and "3 a b c\n" (8 bytes) per face.
  if (static_cast<std::uintmax_t>(nv) > size / 6 || static_cast<std::uintmax_t>(nf) > size / 8)
    return format_error(path, "OFF counts exceed the file size (truncated?)");
  return {};
}

// ASCII OFF is read here, not by CGAL's scanner, which is unsafe on bad input: a COFF whose
// vertex lines do not all hold the same number of entries made it read colours past the line's
// numbers (ASan heap-buffer-overflow in File_scanner_OFF::scan_color, fuzz/fuzz_mesh_off), a
// negative colour index reads before its table, STOFF's texture index is uninitialised without
// colours, and face sizes and indices are doubles cast to size_t (UBSan float-cast-overflow on
// 2.9e30). The format: an optional keyword ([ST][C][N][4]OFF), the vertex and face counts (and
// an edge count), one vertex per line (x y z, or x y z w with 4), one face per line (k and k
// vertex indices); '#' starts a comment, blank lines are skipped, and what follows the numbers
// a line needs (normals, colours, texture coordinates) is ignored, as CGAL does.
// Binary OFF is refused: CGAL's reader takes its counts and face sizes from the file unchecked (a
// count of 3.7e8 vertices in a 300-byte file: 4.4 GB allocated, libFuzzer out-of-memory), and it
// is rare; ASCII OFF, PLY and STL are not.
Result<Soup> read_off(const std::filesystem::path& path, const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  std::vector<std::string> tokens;
  const auto next_line = [&] {  // the tokens of the next line that has any
    tokens.clear();
    while (tokens.empty() && std::getline(in, line)) {
      ++number;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
      std::istringstream words(line);
      for (std::string w; words >> w;) tokens.push_back(w);
    }
    return !tokens.empty();
  };
  const auto integer = [](const std::string& t, long long& v) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && end == t.data() + t.size();
  };
  const auto bad = [&](const std::string& what) -> Result<Soup> {
    return format_error(path, fmt::format("line {}: {}", number, what));
  };
  const auto binary = [&] { return bad("binary OFF is not supported; save the mesh as ASCII OFF, PLY or STL"); };
  if (!next_line()) return format_error(path, "empty OFF file");
  bool homogeneous = false;
  std::size_t used = 0;  // tokens of this line taken
  if (const std::string& kw = tokens[0]; kw.size() >= 3 && kw.compare(kw.size() - 3, 3, "OFF") == 0) {
    if (tokens.size() > 1 && tokens[1] == "BINARY") return binary();
    std::string_view flags(kw.data(), kw.size() - 3);
    if (flags.substr(0, 2) == "ST") flags.remove_prefix(2);
    for (const char f : {'C', 'N', '4'})
      if (!flags.empty() && flags.front() == f) {
        homogeneous = f == '4';
        flags.remove_prefix(1);
      }
    if (!flags.empty()) return bad(fmt::format("OFF variant '{}' is not supported", kw.substr(0, 20)));
    used = 1;
  }
  long long counts[2];
  for (long long& c : counts) {
    if (used == tokens.size()) {
      if (!next_line()) return bad("no vertex and face counts");
      if (tokens[0] == "BINARY") return binary();
      used = 0;
    }
    if (!integer(tokens[used++], c) || c < 0) return bad("bad vertex or face count");
  }
  const long long nv = counts[0], nf = counts[1];
  Soup soup;
  // Counts are not checked against the file's size for every variant (check_off_header): the
  // file's lines bound what is reserved.
  soup.points.reserve(static_cast<std::size_t>(std::min<long long>(nv, static_cast<long long>(text.size() / 6))));
  for (long long i = 0; i < nv; ++i) {
    if (!next_line()) return bad(fmt::format("the file ends at vertex {} of {}", i + 1, nv));
    double c[4] = {0, 0, 0, 1};
    const std::size_t n = homogeneous ? 4 : 3;
    for (std::size_t k = 0; k < n; ++k) {
      char* end = nullptr;
      if (k >= tokens.size() || (c[k] = std::strtod(tokens[k].c_str(), &end), end != tokens[k].c_str() + tokens[k].size()))
        return bad(fmt::format("vertex {} needs {} numbers", i + 1, n));
    }
    if (c[3] == 0) return bad(fmt::format("vertex {} has w = 0", i + 1));
    soup.points.emplace_back(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
  }
  soup.polygons.reserve(static_cast<std::size_t>(std::min<long long>(nf, static_cast<long long>(text.size() / 8))));
  for (long long f = 0; f < nf; ++f) {
    if (!next_line()) return bad(fmt::format("the file ends at face {} of {}", f + 1, nf));
    long long k = -1;
    if (!integer(tokens[0], k) || k < 0 || static_cast<std::size_t>(k) >= tokens.size())
      return bad(fmt::format("face {}: '{}' is not its number of vertices", f + 1, tokens[0].substr(0, 20)));
    Polygon poly;
    for (long long j = 1; j <= k; ++j) {
      long long v = -1;
      if (!integer(tokens[static_cast<std::size_t>(j)], v) || v < 0 || v >= nv)
        return bad(fmt::format("face {} refers to a vertex that does not exist", f + 1));
      poly.push_back(static_cast<std::size_t>(v));
    }
    soup.polygons.push_back(std::move(poly));
  }
  return soup;
}

// ---- OBJ ---------------------------------------------------------------------------------

// The statements CGAL's OBJ reader accepts (and ignores), besides v and f.
bool known_obj_statement(const std::string& word) {
  static const char* const known[] = {
      "vt", "vn", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp", "mtllib",
      "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv", "curv2",
      "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2",
      "q0_2", "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res", "v", "f"};
  return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return word == k; });
}

// The file without the lines whose statement CGAL's reader does not know (readers people use
// skip those: `c 98 1.5` in a head scan), and how many there were and the first one.
struct FilteredObj {
  std::string text;
  std::size_t skipped = 0;
  std::size_t first_line = 0;
  std::string first;
};
FilteredObj filter_obj(const std::filesystem::path& path) {
  FilteredObj out;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream iss(line);
    std::string word;
    if ((iss >> word) && word[0] != '#' && !known_obj_statement(word) &&
        std::all_of(word.begin(), word.end(), [](char c) { return std::isprint(static_cast<unsigned char>(c)) != 0; })) {
      if (out.skipped++ == 0) out.first_line = number, out.first = line.substr(0, 60);
      continue;
    }
    out.text += line;
    out.text += '\n';
  }
  return out;
}

// Why CGAL's OBJ reader refused the file: the first offending line, for a useful message.
Error diagnose_obj(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t number = 0;
  bool any_face = false, any_vertex = false;
  while (std::getline(in, line) && number < 10'000'000) {
    ++number;
    std::istringstream iss(line);
    std::string word;
    if (!(iss >> word) || word[0] == '#') continue;
    const bool printable = std::all_of(word.begin(), word.end(), [](char c) {
      return std::isprint(static_cast<unsigned char>(c)) != 0;
    });
    if (!printable) return format_error(path, fmt::format("line {}: binary data, not an OBJ file", number));
    if (word == "v") {
      any_vertex = true;
      double xyz[3];
      for (double& c : xyz) {
        std::string tok;
        char* end = nullptr;
        if (!(iss >> tok) || (c = std::strtod(tok.c_str(), &end), end != tok.c_str() + tok.size()))
          return format_error(path, fmt::format("line {}: bad vertex '{}'", number, line.substr(0, 60)));
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        return make_error(ErrorCode::kInvalidMesh,
                          fmt::format("{}: line {}: NaN or infinite vertex coordinate; fix or re-export the file",
                                      path.string(), number));
    } else if (word == "f") {
      any_face = true;
    }
    // Other statements are skipped (filter_obj); they are not why the file was refused.
  }
  if (!any_vertex || !any_face) return format_error(path, "no vertices or no faces in the OBJ file");
  return format_error(path, "not a valid OBJ file (a bad face line?)");
}

// ---- Common ------------------------------------------------------------------------------

Result<TriangleMesh> to_mesh(const std::filesystem::path& path, Soup& soup) {
  if (soup.polygons.empty()) return format_error(path, "no triangles in the file");
  if (soup.points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return format_error(path, "too many vertices");
  TriangleMesh mesh;
  mesh.vertices.reserve(soup.points.size());
  for (const Point& p : soup.points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  mesh.triangles.reserve(soup.polygons.size());
  const std::size_t n = soup.points.size();
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const Polygon& poly = soup.polygons[f];
    if (poly.size() < 3)
      return format_error(path, fmt::format("face {} has {} vertices; a face needs at least 3", f + 1, poly.size()));
    for (std::size_t v : poly)
      if (v >= n)
        return format_error(path, fmt::format("face {} refers to a vertex that does not exist", f + 1));
    // Fan-triangulate polygons (exact for convex ones, which is what exporters write).
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      mesh.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  }
  return mesh;
}

}  // namespace

Result<TriangleMesh> read_mesh(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    return make_error(ErrorCode::kIo, fmt::format("{}: cannot read: {}", path.string(), ec.message()));
  if (!std::filesystem::exists(st))
    return make_error(ErrorCode::kIo, fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(st))
    return make_error(ErrorCode::kIo, fmt::format("{}: is a directory, not a mesh file", path.string()));
  if (!std::filesystem::is_regular_file(st))
    return make_error(ErrorCode::kIo, fmt::format("{}: not a regular file", path.string()));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return make_error(ErrorCode::kIo, fmt::format("{}: cannot read: {}", path.string(), ec.message()));
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
      return make_error(ErrorCode::kIo, fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  }
  const std::string ext = lower(path.extension().string());
  if (ext != ".obj" && ext != ".stl" && ext != ".ply" && ext != ".off")
    return format_error(path, fmt::format("unknown mesh format '{}' (use .obj, .stl, .ply or .off)", ext));
  if (size == 0) return format_error(path, "empty file");

  try {
    Soup soup;
    if (ext == ".stl") {
      Result<Soup> r = read_stl(path, size);
      if (!r) return r.error();
      soup = std::move(*r);
    } else if (ext == ".obj") {
      std::ifstream in(path);
      bool ok;
      {
        Silence quiet;
        ok = CGAL::IO::read_OBJ(in, soup.points, soup.polygons, CGAL::parameters::verbose(false));
      }
      if (!ok) {
        // CGAL refuses statements it does not know; other readers skip them with a warning.
        const FilteredObj filtered = filter_obj(path);
        if (filtered.skipped > 0) {
          soup = {};
          std::istringstream again(filtered.text);
          Silence quiet;
          ok = CGAL::IO::read_OBJ(again, soup.points, soup.polygons, CGAL::parameters::verbose(false));
        }
        if (!ok) return diagnose_obj(path);
        if (warnings)
          warnings->push_back(fmt::format("{}: skipped {} line(s) with a statement the OBJ reader does not know (first: line {}, '{}')",
                                          path.filename().string(), filtered.skipped, filtered.first_line, filtered.first));
      }
    } else if (ext == ".ply") {
      if (Status s = check_ply_header(path, size); !s) return s.error();
      std::ifstream in(path, std::ios::binary);
      bool ok;
      {
        Silence quiet;
        ok = CGAL::IO::read_PLY(in, soup.points, soup.polygons, CGAL::parameters::verbose(false));
      }
      if (!ok) return format_error(path, "not a valid PLY mesh (truncated, or no vertex_indices faces)");
    } else {
      if (Status s = check_off_header(path, size); !s) return s.error();
      std::string text;
      {
        std::ifstream file(path, std::ios::binary);
        std::ostringstream all;
        all << file.rdbuf();
        text = std::move(all).str();
      }
      Result<Soup> off = read_off(path, text);
      if (!off) return off.error();
      soup = std::move(*off);
    }
    return to_mesh(path, soup);
  } catch (const std::bad_alloc&) {
    return format_error(path, "file too large or corrupt (out of memory while reading)");
  } catch (const std::exception& e) {
    return format_error(path, fmt::format("cannot parse: {}", e.what()));
  } catch (...) {
    return format_error(path, "cannot parse");
  }
}

}  // namespace zomefab
