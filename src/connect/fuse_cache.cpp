// FuseCache (fuse_cache.hpp): unions of pieces and pegs, by name.
#include "connect/fuse_cache.hpp"

#include <xxhash.h>

#include <array>
#include <cstring>

namespace zomefab {

namespace {
template <class T>
void append_bits(std::string& s, const T& v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  s.append(bytes, sizeof(T));
}
std::size_t bytes_of(const Result<TriangleMesh>& r) {
  if (!r) return r.error().message.size() + 64;
  return r->vertices.size() * sizeof(Eigen::Vector3d) + r->triangles.size() * sizeof(std::array<int, 3>) + 64;
}
}  // namespace

std::uint64_t mesh_content_name(const TriangleMesh& m) {
  // XXH3 over the vertices' bits, then the triangles, then the two counts. The order search names
  // every solid it tries (max-planck at 1 m: 12,896 trials, a fused piece some MB each); a
  // byte-at-a-time FNV-1a took 6 % of that build's CPU samples, all on the search's one thread.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double) && sizeof(std::array<int, 3>) == 3 * sizeof(int));
  std::uint64_t h = XXH3_64bits(m.vertices.data(), m.vertices.size() * sizeof(Eigen::Vector3d));
  h = XXH3_64bits_withSeed(m.triangles.data(), m.triangles.size() * sizeof(std::array<int, 3>), h);
  const std::uint64_t sizes[2] = {m.vertices.size(), m.triangles.size()};
  return XXH3_64bits_withSeed(sizes, sizeof sizes, h);
}

std::string FuseCache::key(std::uint64_t piece, const std::vector<Peg>& pegs) {
  std::string s;
  append_bits(s, piece);
  for (const Peg& g : pegs) {
    append_bits(s, g.ball), append_bits(s, g.hole), append_bits(s, static_cast<int>(g.color));
    append_bits(s, g.root_mm), append_bits(s, g.length_mm), append_bits(s, g.landing_angle_deg);
    for (int k = 0; k < 3; ++k) append_bits(s, g.landing_mm[k]);
    append_bits(s, g.boss_top_mm.size());
    for (double t : g.boss_top_mm) append_bits(s, t);
  }
  return s;
}

std::optional<Result<TriangleMesh>> FuseCache::find(std::uint64_t piece, const std::vector<Peg>& pegs) const {
  const std::string k = key(piece, pegs);
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = unions_.find(k);
  if (it == unions_.end()) {
    ++misses_;
    return std::nullopt;
  }
  ++hits_;
  return it->second;
}

void FuseCache::store(std::uint64_t piece, const std::vector<Peg>& pegs, const Result<TriangleMesh>& fused) {
  std::string k = key(piece, pegs);
  const std::size_t size = bytes_of(fused);
  if (size > max_bytes_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (unions_.count(k)) return;
  while (bytes_ + size > max_bytes_ && !age_.empty()) {
    const auto old = unions_.find(age_.front());
    bytes_ -= bytes_of(old->second);
    unions_.erase(old);
    age_.pop_front();
  }
  unions_.emplace(k, fused);
  age_.push_back(std::move(k));
  bytes_ += size;
}

}  // namespace zomefab
