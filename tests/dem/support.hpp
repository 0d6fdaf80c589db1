#pragma once
// Shared set-ups for the DEM tests: the thesis soil and steel (thesis Table 5.5) and helpers.
#include "draftlab/dem/system.hpp"

namespace draftlab::dem::testing {

// Thesis Table 5.5: soil G = 1e7 Pa, nu = 0.25, rho = 1818 kg/m3; steel G = 7e10 Pa, nu = 0.3, rho = 7850.
Material soil();
Material steel();

struct TwoMaterials {
  System system;
  int soil;
  int steel;
};

// A system with soil and steel and the same interaction for every pair, gravity off unless given.
TwoMaterials make_system(const Interaction& in, Vec3 gravity = Vec3::Zero(), int threads = 1);

}  // namespace draftlab::dem::testing
