// The last repair of a piece's crossings, on its STL mesh (private to the library; build_job).
#pragma once

#include <cstddef>

#include "zomefab/mesh.hpp"

namespace zomefab {

// repair_crossings, but slivers that are not exactly flat and that CGAL could not collapse or
// flip are kept when nothing crosses any more. For the float-rounded mesh an STL is written
// from, where nothing is computed after: a sliver of 1e-15 mm² is harmless to a slicer and to
// validate (cow at 400 mm on prusa-mk4: the repair of 7 pairs left two caps, 0.1 and 0.36 mm
// long, whose neighbours CGAL would not flip, and refusing them failed the build with exit 3).
// Earlier stages keep repair_crossings: the cut's checks and the booleans want no sliver.
std::size_t repair_crossings_keeping_slivers(TriangleMesh& mesh, std::size_t* left = nullptr);

}  // namespace zomefab
