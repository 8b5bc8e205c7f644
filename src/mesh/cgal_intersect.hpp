// Whether two closed triangle meshes overlap as solids (private to the library; the validator's
// test of printed pieces). CGAL lives in cgal_intersect.cpp only.
#pragma once

#include "zomefab/mesh.hpp"

namespace zomefab {

// True when the surfaces of `a` and `b` intersect (touching counts; exact predicates) or one
// solid contains the other. The containment test assumes closed meshes (inside by ray casting);
// for open ones it is a best guess.
bool solids_intersect(const TriangleMesh& a, const TriangleMesh& b);

// True when the surfaces of `a` and `b` meet (touching counts; exact predicates), without the
// containment test: for callers that know neither solid can hold the other (a peg, whose nub
// sits in a ball hole, against a shell piece), so no distance tree is built.
bool surfaces_intersect(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace zomefab
