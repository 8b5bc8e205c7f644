// lib3mf 1.x handles released when they go out of scope (private to src/io).
#pragma once
#include <Model/COM/NMR_DLLInterfaces.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

namespace zomefab::lib3mf {

struct Release {
  void operator()(NMR::PLib3MFBase* p) const {
    if (p) NMR::lib3mf_release(p);
  }
};
template <class T>
using Handle = std::unique_ptr<T, Release>;

// The 3MF a writer makes, written once into memory. (lib3mf_writer_getstreamsize writes the
// whole file to count its bytes, then writetobuffer writes it again: twice the zip and XML work,
// 7 s on one core for assembled.3mf at 1 m.) The zip writer seeks back to patch its headers,
// so the sink keeps a position.
inline std::optional<std::string> write_to_memory(NMR::PLib3MFModelWriter* writer) {
  struct Sink {
    std::string bytes;
    std::size_t at = 0;
  } sink;
  using Write = std::uint32_t (*)(std::uint8_t*, std::uint32_t, void*);
  using Seek = std::uint32_t (*)(std::uint64_t, void*);
  const Write write = [](std::uint8_t* data, std::uint32_t n, void* user) -> std::uint32_t {
    Sink& s = *static_cast<Sink*>(user);
    if (s.at + n > s.bytes.size()) s.bytes.resize(s.at + n);
    std::memcpy(s.bytes.data() + s.at, data, n);
    s.at += n;
    return 0;
  };
  const Seek seek = [](std::uint64_t to, void* user) -> std::uint32_t {
    Sink& s = *static_cast<Sink*>(user);
    if (to > s.bytes.size()) return 1;
    s.at = static_cast<std::size_t>(to);
    return 0;
  };
  if (NMR::lib3mf_writer_writetocallback(writer, reinterpret_cast<void*>(write), reinterpret_cast<void*>(seek), &sink) != LIB3MF_OK ||
      sink.bytes.empty())
    return std::nullopt;
  return std::move(sink.bytes);
}

}  // namespace zomefab::lib3mf
