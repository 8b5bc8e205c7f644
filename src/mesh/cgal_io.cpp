// Reading meshes with CGAL's polygon-soup readers. The only CGAL translation unit of mesh intake.
// Files are checked with plain C++ first (readable, header counts consistent with the file size)
// so that CGAL never sees a file that could make it allocate wildly or loop for long.
#include <algorithm>
#include <cctype>
#include <cerrno>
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
#include <system_error>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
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
// least one byte), so that a corrupt count cannot make the reader run for long.
Status check_ply_header(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t header_bytes = 0;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) return format_error(path, "not a PLY file");
  header_bytes += line.size() + 1;
  std::uintmax_t items = 0;
  bool ended = false, any_element = false;
  while (std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (header_bytes > (1u << 20)) break;
    std::istringstream iss(line);
    std::string word;
    iss >> word;
    if (word == "end_header") {
      ended = true;
      break;
    }
    // CGAL's reader adds a property to the last element read: before any, it took back() of an
    // empty vector (UBSan, fuzz/fuzz_mesh_ply).
    if (word == "property" && !any_element) return format_error(path, "PLY header has a property before any element");
    if (word == "element") {
      any_element = true;
      std::string name;
      long long n = -1;
      if (!(iss >> name >> n) || n < 0) return format_error(path, "bad PLY element line: " + line.substr(0, 80));
      items += static_cast<std::uintmax_t>(n);
    }
  }
  if (!ended) return format_error(path, "PLY header has no end_header");
  if (items > size) return format_error(path, "PLY header counts exceed the file size (truncated?)");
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

// CGAL's ASCII OFF scanner reads colours and texture coordinates out of bounds: a COFF whose
// vertex lines do not all hold the same number of entries makes it read past the line's
// numbers (heap-buffer-overflow under ASan, found by fuzz/fuzz_mesh_off), a negative colour
// index reads before its colour table, and STOFF's texture index is uninitialised without
// colours. We use neither: the text is read as the plain OFF it holds, the keyword without its
// "ST" and "C" (the scanner then takes the first numbers of each line and ignores the rest).
// Binary OFF (read field by field) is left as it is.
void drop_off_colours_and_textures(std::string& text) {
  // Where CGAL's header reader finds the keyword: after blanks and '#' comment lines.
  std::size_t at = 0;
  while ((at = text.find_first_not_of(" \t\r\n\v\f", at)) != std::string::npos && text[at] == '#')
    at = text.find('\n', at);
  if (at == std::string::npos) return;
  std::size_t end = at;
  while (end < text.size() && end - at < 41 && std::isalnum(static_cast<unsigned char>(text[end]))) ++end;
  std::size_t next = text.find_first_not_of(" \t\r\n\v\f", end);
  if (next != std::string::npos && text.compare(next, 6, "BINARY") == 0) return;
  std::size_t cut = at;
  if (text.compare(cut, 2, "ST") == 0) cut += 2;
  if (cut < end && text[cut] == 'C') ++cut;
  if (cut < end) text.erase(at, cut - at);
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
      drop_off_colours_and_textures(text);
      std::istringstream in(text);
      bool ok;
      {
        Silence quiet;
        ok = CGAL::IO::read_OFF(in, soup.points, soup.polygons, CGAL::parameters::verbose(false));
      }
      if (!ok) return format_error(path, "not a valid OFF file");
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
