#pragma once
// Rigid clumps of spheres: mass, centre of mass and inertia computed from the spheres, sphere
// positions stored in the principal frame of the inertia tensor.
#include <vector>

#include "draftlab/dem/types.hpp"

namespace draftlab::dem {

struct ClumpSphere {
  Vec3 position;  // in the clump's own frame (any origin)
  double radius;
};

enum class ClumpMass {
  sum_of_spheres,  // each sphere counted whole (overlaps counted twice): the textbook composite body
  union_volume,    // the volume the spheres enclose together, as EDEM computes it (grid quadrature)
};

struct ClumpTemplate {
  std::vector<ClumpSphere> spheres;  // positions relative to the centre of mass, in the principal frame
  double mass_kg = 0;
  double volume_m3 = 0;
  Vec3 principal_inertia;            // kg m^2, about the principal axes
  Quat principal_frame;              // rotation from the principal frame to the input frame
  Vec3 centre_of_mass;               // in the input frame
};

// Throws InputError for fewer than one sphere, a non-positive radius or density.
ClumpTemplate make_clump(const std::vector<ClumpSphere>& spheres, double density_kg_per_m3,
                         ClumpMass mode = ClumpMass::sum_of_spheres, int grid_cells_per_axis = 160);

}  // namespace draftlab::dem
