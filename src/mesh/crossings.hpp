// The last repair of a piece's crossings, on its STL mesh, and the repair of crossings already
// counted (private to the library; build_job, the cut).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "zomefab/mesh.hpp"

namespace zomefab {

// repair_crossings, but slivers that are not exactly flat and that CGAL could not collapse or
// flip are kept when nothing crosses any more. For the float-rounded mesh an STL is written
// from, where nothing is computed after: a sliver of 1e-15 mm² is harmless to a slicer and to
// validate (cow at 400 mm on prusa-mk4: the repair of 7 pairs left two caps, 0.1 and 0.36 mm
// long, whose neighbours CGAL would not flip, and refusing them failed the build with exit 3).
// Earlier stages keep repair_crossings: the cut's checks and the booleans want no sliver.
std::size_t repair_crossings_keeping_slivers(TriangleMesh& mesh, std::size_t* left = nullptr);

// repair_crossings of a mesh whose crossing pairs were just counted (`pairs`, as crossing_pairs
// gives them on the mesh as it is): the repair's own first count, a whole pass over the mesh,
// is not made again (the cut's pieces, counted by the snap: a fifth of the cut's meshing time on
// max-planck at 400 mm).
std::size_t repair_counted_crossings(TriangleMesh& mesh, const std::vector<std::array<int, 2>>& pairs, std::size_t* left = nullptr);

}  // namespace zomefab
