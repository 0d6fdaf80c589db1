#include "support.hpp"

namespace draftlab::dem::testing {

Material soil() { return {"soil", 1e7, 0.25, 1818}; }
Material steel() { return {"steel", 7e10, 0.3, 7850}; }

TwoMaterials make_system(const Interaction& in, Vec3 gravity, int threads) {
  Settings st;
  st.gravity = gravity;
  st.threads = threads;
  TwoMaterials t{System(st), 0, 0};
  t.soil = t.system.add_material(soil());
  t.steel = t.system.add_material(steel());
  t.system.set_interaction(t.soil, t.soil, in);
  t.system.set_interaction(t.soil, t.steel, in);
  t.system.set_interaction(t.steel, t.steel, in);
  return t;
}

}  // namespace draftlab::dem::testing
