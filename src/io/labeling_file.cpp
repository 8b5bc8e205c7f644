#include "zomefab/labeling_file.hpp"

#include <bit>
#include <cstdint>

namespace zomefab {

namespace {

constexpr std::string_view kMagic = "ZFLABEL1";

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_i32(std::string& out, int v) { put_u32(out, static_cast<std::uint32_t>(v)); }
void put_f64(std::string& out, double d) {
  const auto v = std::bit_cast<std::uint64_t>(d);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

// Reads from the front of `rest`; every read fails once the bytes run out.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : rest_(bytes) {}
  bool ok() const { return ok_; }
  bool done() const { return rest_.empty(); }
  std::uint64_t raw(int n) {
    if (!ok_ || rest_.size() < static_cast<std::size_t>(n)) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(rest_[static_cast<std::size_t>(i)])) << (8 * i);
    rest_.remove_prefix(static_cast<std::size_t>(n));
    return v;
  }
  int i32() { return static_cast<int>(static_cast<std::int32_t>(static_cast<std::uint32_t>(raw(4)))); }
  double f64() { return std::bit_cast<double>(raw(8)); }
  // A count that must be in [0, max] and whose entries of `entry_bytes` must still be there.
  int count(long long max, std::size_t entry_bytes) {
    const int n = i32();
    if (!ok_ || n < 0 || n > max || rest_.size() / entry_bytes < static_cast<std::size_t>(n)) ok_ = false;
    return ok_ ? n : 0;
  }

 private:
  std::string_view rest_;
  bool ok_ = true;
};

}  // namespace

std::string labeling_file_bytes(const LabelingProblem& p, const std::vector<int>& initial) {
  std::string out(kMagic);
  put_i32(out, p.nodes);
  put_i32(out, p.labels);
  for (const auto& d : p.data) {
    put_i32(out, static_cast<int>(d.size()));
    for (const auto& [l, c] : d) put_i32(out, l), put_f64(out, c);
  }
  put_i32(out, static_cast<int>(p.edges.size()));
  for (std::size_t e = 0; e < p.edges.size(); ++e) {
    put_i32(out, p.edges[e][0]);
    put_i32(out, p.edges[e][1]);
    put_f64(out, e < p.edge_weight.size() ? p.edge_weight[e] : 0.0);
  }
  put_i32(out, static_cast<int>(p.label_cost.size()));
  for (double h : p.label_cost) put_f64(out, h);
  put_i32(out, static_cast<int>(initial.size()));
  for (int l : initial) put_i32(out, l);
  return out;
}

Result<LabelingFile> parse_labeling_file(std::string_view bytes) {
  const auto bad = [](const char* what) {
    return make_error(ErrorCode::kFormat, std::string("not a labeling problem file (") + what + ")");
  };
  if (bytes.substr(0, kMagic.size()) != kMagic) return bad("no ZFLABEL1 header");
  Reader r(bytes.substr(kMagic.size()));
  LabelingFile f;
  LabelingProblem& p = f.problem;
  constexpr long long kMax = 0x7fffffff;
  p.nodes = r.count(kMax, 4);  // each node has at least its count
  p.labels = r.i32();
  if (!r.ok() || p.labels < 0) return bad("truncated or negative sizes");
  p.data.resize(static_cast<std::size_t>(p.nodes));
  for (auto& d : p.data) {
    const int n = r.count(kMax, 12);
    d.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const int l = r.i32();
      d.emplace_back(l, r.f64());
    }
    if (!r.ok()) return bad("truncated in the data costs");
  }
  const int m = r.count(kMax, 16);
  p.edges.reserve(static_cast<std::size_t>(m));
  p.edge_weight.reserve(static_cast<std::size_t>(m));
  for (int e = 0; e < m; ++e) {
    const int a = r.i32(), b = r.i32();
    p.edges.push_back({a, b});
    p.edge_weight.push_back(r.f64());
  }
  if (!r.ok()) return bad("truncated in the edges");
  const int h = r.count(p.labels, 8);
  for (int i = 0; i < h; ++i) p.label_cost.push_back(r.f64());
  if (!r.ok() || (h != 0 && h != p.labels)) return bad("label costs: neither none nor one per label");
  const int k = r.count(p.nodes, 4);
  for (int i = 0; i < k; ++i) f.initial.push_back(r.i32());
  if (!r.ok() || (k != 0 && k != p.nodes)) return bad("initial labels: neither none nor one per node");
  if (!r.done()) return bad("bytes after the end");
  return f;
}

}  // namespace zomefab
