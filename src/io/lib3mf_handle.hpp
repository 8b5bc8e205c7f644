// lib3mf 1.x handles released when they go out of scope (private to src/io).
#pragma once
#include <Model/COM/NMR_DLLInterfaces.h>

#include <memory>

namespace zomefab::lib3mf {

struct Release {
  void operator()(NMR::PLib3MFBase* p) const {
    if (p) NMR::lib3mf_release(p);
  }
};
template <class T>
using Handle = std::unique_ptr<T, Release>;

}  // namespace zomefab::lib3mf
