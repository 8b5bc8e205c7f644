// Progress reporting for long stages: the library calls this, the command line draws it.
#pragma once
#include <functional>
#include <string_view>

namespace zomefab {

// stage: a short name ("cube lattice"); fraction in [0, 1].
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

inline void report(const ProgressFn& fn, std::string_view stage, double fraction) {
  if (fn) fn(stage, fraction);
}

}  // namespace zomefab
