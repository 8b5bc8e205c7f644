// The frame energy of the paper (Eq. 1-5): distance to the surface with the forbidden-zone
// penalty, regularity, valence and simplicity.
#pragma once
#include <string>

#include "zomefab/frame.hpp"
#include "zomefab/free_region.hpp"
#include "zomefab/surface_samples.hpp"

namespace zomefab {

enum class DistanceMode {
  // For every surface sample, the distance to the nearest ball (what the shell's pegs need; what
  // the authors' code measured, over triangle centroids).
  kSurfaceToBall,
  // For every ball, the distance to the surface (the paper's Eq. 2, averaged over nodes).
  kBallToSurface,
};
const char* distance_mode_name(DistanceMode m);

struct EnergyWeights {
  // Defaults chosen by measurement on the shared models (docs/design.md, "Energy weights");
  // the authors used 1, 100, 1, 1, under which the cube lattice is often already the minimum.
  double dist = 1, reg = 10, val = 0.1, sim = 1;
};

struct EnergyOptions {
  EnergyWeights weights;
  DistanceMode mode = DistanceMode::kSurfaceToBall;
  double d_norm_mm = 46.2685;  // L: one B0 strut (the authors used 47.3)
  double n_target = 0;         // N_target for E_sim (balls + struts); 0 = choose from the model
};

struct EnergyTerms {
  double dist = 0, reg = 0, val = 0, sim = 0;  // unweighted terms
  double over_inventory = 0;                   // parts beyond the inventory (optimizer only)
  double total = 0;                            // weighted sum
};

// F(d) of the forbidden zone (Zimmer et al. 2014 as the authors implemented it):
// a·(d − L/3)² for d ≤ L with a = L/(L − L/3)², and 70 beyond L.
double forbidden_zone(double d, double L);
// d²·(1 + F(d)): the distance cost of one sample (or node) before normalization.
double distance_cost(double d, double L);

// N_target chosen from the model: the parts a frame needs to hold a ball within one B0 length
// of every point of the surface (see docs/design.md, "N_target").
double default_n_target(double surface_area_mm2, double d_norm_mm);

// The energy of a frame from scratch (the reference the optimizer's incremental sums must equal).
// `region` gives ball-to-surface distances for DistanceMode::kBallToSurface.
EnergyTerms frame_energy(const Frame& frame, const SurfaceSamples& samples, const FreeRegion& region,
                         const EnergyOptions& options);

}  // namespace zomefab
