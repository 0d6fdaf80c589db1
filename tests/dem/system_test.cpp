// Whole-system behaviour: same physics on 1 and 2 threads (bitwise), checkpoint/restart bit for
// bit, refusal of unstable steps, blow-up detection, input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>

#include "draftlab/core/error.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

constexpr double kR = 0.004;

// A cohesive pile of spheres and clumps falling into a box onto a moving plate: every code path
// of the force loop (pairs, planes, mesh, JKR, rolling, clumps).
System make_pile(int threads) {
  Settings st;
  st.threads = threads;
  st.parallel_threshold = 0;  // run every loop in parallel even for this small pile
  System s(st);
  const int soil = s.add_material(testing::soil());
  const int steel = s.add_material(testing::steel());
  s.set_interaction(soil, soil, {.restitution = 0.2, .static_friction = 0.4, .rolling_friction = 0.06,
                                 .surface_energy_J_per_m2 = 5.0, .rolling = Rolling::constant_torque,
                                 .normal = NormalLaw::jkr});
  s.set_interaction(soil, steel, {.restitution = 0.3, .static_friction = 0.5, .rolling_friction = 0.05,
                                  .cohesion = Cohesion::sjkr, .cohesion_energy_density_J_per_m3 = 5e4,
                                  .rolling = Rolling::epsd2});
  s.set_interaction(steel, steel, {});
  s.add_box({-0.035, -0.035, 0}, {0.035, 0.035, 0.3}, steel);
  s.add_mesh(make_rectangle(2, 0.004, {-0.02, -0.02, 0}, {0.02, 0.02, 0}), steel, {.velocity = {0.01, 0, 0}}, "plate");
  const ClumpTemplate clump = make_clump({{{-0.6 * kR, 0, 0}, 0.6 * kR}, {{0.6 * kR, 0, 0}, 0.6 * kR}, {{0, 0.6 * kR, 0}, 0.6 * kR}}, 1818);
  // A jittered lattice (no initial overlaps) with random velocities, so that collisions start at once.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.001, 0.001), u(-0.3, 0.3);
  for (int k = 0; k < 300; ++k) {
    const int i = k % 4, j = (k / 4) % 4, layer = k / 16;
    const Vec3 p(-0.021 + 0.014 * i + jitter(rng), -0.021 + 0.014 * j + jitter(rng), 0.0096 + 0.014 * layer);
    const Vec3 v(u(rng), u(rng), -0.5 + u(rng));
    if (k % 5 == 0) s.add_clump(clump, p, Quat(Eigen::AngleAxisd(k, Vec3(1, 2, 3).normalized())), soil, v);
    else s.add_sphere(p, kR * (0.8 + 0.4 * (k % 7) / 6.0), soil, v);
  }
  s.set_time_step(0.2 * s.rayleigh_time_step());
  return s;
}

bool same_bits(const System& a, const System& b) {
  const auto pa = a.sphere_positions(), pb = b.sphere_positions();
  const auto va = a.sphere_velocities(), vb = b.sphere_velocities();
  return pa.size() == pb.size() && std::memcmp(pa.data(), pb.data(), pa.size_bytes()) == 0 &&
         std::memcmp(va.data(), vb.data(), va.size() * sizeof(Vec3)) == 0;
}

TEST(Determinism, PileSettlesBitwiseEqualOnOneAndTwoThreads) {
  System one = make_pile(1), two = make_pile(2);
  std::size_t surface_contacts = 0, contacts = 0;
  // Halfway the pile's top is skimmed, as a soil bin's is (a removal renumbers the spheres).
  auto high = [](const BodyState& b) { return b.position.z() > 0.05; };
  for (int k = 0; k < 20; ++k) {
    if (k == 10) one.remove_bodies(high), two.remove_bodies(high);
    one.run(100);
    two.run(100);
    surface_contacts = std::max(surface_contacts, one.surface_contact_count());
    contacts = std::max(contacts, one.contact_count());
  }
  EXPECT_GT(contacts, 20u);
  EXPECT_GT(surface_contacts, 2u);
  EXPECT_GT(one.neighbour_rebuilds(), 2u);
  EXPECT_LT(one.body_count(), 300u);  // the skim took some
  EXPECT_TRUE(same_bits(one, two));
  EXPECT_EQ(one.kinetic_energy_J(), two.kinetic_energy_J());
  EXPECT_EQ(one.surface_load(5).force, two.surface_load(5).force);
}

TEST(Checkpoint, RestartContinuesBitForBit) {
  // One checkpoint is written just after a removal (the lists it holds must fit the spheres left),
  // and a system read back from the other removes bodies before its first step (from lists read
  // back, with no step run since the read).
  auto high = [](const BodyState& b) { return b.position.z() > 0.05; };
  auto higher = [](const BodyState& b) { return b.position.z() > 0.03; };
  System straight = make_pile(2);
  straight.run(600);
  straight.remove_bodies(high);
  straight.run(300);
  straight.remove_bodies(higher);
  straight.run(300);
  System first = make_pile(2);
  first.run(600);
  first.remove_bodies(high);
  const auto file = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / "pile.dlckpt";
  first.write_checkpoint(file);
  System second = System::read_checkpoint(file);
  second.run(300);
  second.write_checkpoint(file);
  System restarted = System::read_checkpoint(file);
  restarted.remove_bodies(higher);
  restarted.run(300);
  EXPECT_EQ(restarted.step_count(), 1200);
  EXPECT_LT(restarted.body_count(), second.body_count());
  EXPECT_TRUE(same_bits(straight, restarted));
  EXPECT_EQ(straight.surface_load(5).force, restarted.surface_load(5).force);
}

TEST(Checkpoint, CorruptFileIsAnInputError) {
  const auto file = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / "corrupt.dlckpt";
  {
    std::ofstream out(file, std::ios::binary);
    out << "DLDEMCK4 and then nothing useful";
  }
  EXPECT_THROW(System::read_checkpoint(file), InputError);
}

// A checkpoint of an earlier format (its columns differ) is refused by name, not misread.
TEST(Checkpoint, AnEarlierFormatIsRefusedByName) {
  const auto file = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / "format3.dlckpt";
  {
    std::ofstream out(file, std::ios::binary);
    out << "DLDEMCK3 and the columns of format 3";
  }
  try {
    System::read_checkpoint(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format 3"), std::string::npos) << e.what();
  }
}

TEST(TimeStep, StepsAboveHalfTheRayleighStepAreRefused) {
  auto t = testing::make_system({});
  t.system.add_sphere({0, 0, 0}, kR, t.soil);
  const double tr = t.system.rayleigh_time_step();
  // pi R sqrt(rho/G) / (0.1631 nu + 0.8766) for the thesis soil: 1.84697e-4 s (bench/dem/liggghts/in.common).
  EXPECT_NEAR(tr, 1.84697e-4, 1e-9);
  EXPECT_NO_THROW(t.system.set_time_step(0.2 * tr));
  try {
    t.system.set_time_step(0.6 * tr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "time_step_s");
  }
  EXPECT_EQ(t.system.time_step_s(), 0.2 * tr);  // the refused step left the old one in place
}

// Two clumps of n nearly coincident spheres touch through n x n pairs: n^2 times a pair's
// stiffness on the clump's mass M, a contact frequency sqrt(n^2 m / M) times a sphere pair's
// (the engine's refusal, System::Impl::check_time_step). Three spheres 0.04 R apart counted
// whole (M = 3 m): sqrt(3), so the 50 % refusal falls at 0.5 / sqrt(3) = 28.9 % of the sphere's
// Rayleigh step. Spheres 2 R apart (touching, as in a triangle) do not coincide: factor 1.
TEST(Stability, StepRefusalCountsAClumpsCoincidentSpheres) {
  auto t = testing::make_system({});
  const ClumpTemplate close = make_clump({{{-0.04 * kR, 0, 0}, kR}, {{0, 0, 0}, kR}, {{0.04 * kR, 0, 0}, kR}}, 1818,
                                         ClumpMass::sum_of_spheres);
  t.system.add_clump(close, {0, 0, 0}, Quat::Identity(), t.soil);
  const double tr = t.system.rayleigh_time_step();  // of the sphere
  EXPECT_NO_THROW(t.system.set_time_step(0.28 * tr));
  try {
    t.system.set_time_step(0.30 * tr);
    FAIL() << "a step past 0.5 / sqrt(3) of the Rayleigh step was taken for a clump of coincident spheres";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "time_step_s");
    EXPECT_NE(std::string(e.what()).find("clump"), std::string::npos) << e.what();
  }
  auto u = testing::make_system({});
  const double d = 2 * kR / std::sqrt(3.0);
  const ClumpTemplate apart = make_clump({{{d, 0, 0}, kR}, {{-d / 2, d * std::sqrt(3.0) / 2, 0}, kR},
                                          {{-d / 2, -d * std::sqrt(3.0) / 2, 0}, kR}},
                                         1818, ClumpMass::sum_of_spheres);
  u.system.add_clump(apart, {0, 0, 0}, Quat::Identity(), u.soil);
  EXPECT_NO_THROW(u.system.set_time_step(0.45 * u.system.rayleigh_time_step()));
}

TEST(Stability, OverlapBlowUpAbortsWithAClearMessage) {
  Settings st;
  st.max_rayleigh_fraction = 100;  // let a far too large step through, to see the guard fire
  st.gravity = Vec3::Zero();
  System s(st);
  const int soil = s.add_material(testing::soil());
  s.set_interaction(soil, soil, {.restitution = 0.9});
  s.add_sphere({-kR, 0, 0}, kR, soil, {2, 0, 0});
  s.add_sphere({kR, 0, 0}, kR, soil, {-2, 0, 0});
  s.set_time_step(3 * s.rayleigh_time_step());
  try {
    s.run(100);
    FAIL() << "no instability detected";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("unstable at step"), std::string::npos) << e.what();
  }
}

TEST(Setup, MissingInteractionAndBadMaterialAreInputErrors) {
  System s;
  EXPECT_THROW(s.add_material({"mud", -1, 0.3, 1000}), InputError);
  const int a = s.add_material(testing::soil());
  const int b = s.add_material(testing::steel());
  s.set_interaction(a, a, {});
  EXPECT_THROW(s.coefficients(a, b), InputError);
  EXPECT_THROW(s.set_interaction(a, b, {.restitution = 0}), InputError);
  EXPECT_THROW(s.add_sphere({0, 0, 0}, 0.0, a), InputError);
  EXPECT_THROW(s.add_sphere({0, 0, 0}, kR, 7), InputError);
}

TEST(Setup, RemovedBodiesLeaveTheOthersAndTheirIds) {
  auto t = testing::make_system({}, {0, 0, -9.81});
  const BodyId a = t.system.add_sphere({0, 0, 0}, kR, t.soil);
  const BodyId b = t.system.add_sphere({0.1, 0, 0}, kR, t.soil);
  t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
  t.system.run(10);
  t.system.remove_bodies([](const BodyState& s) { return s.position.x() > 0.05; });
  EXPECT_EQ(t.system.body_count(), 1u);
  EXPECT_TRUE(t.system.has_body(a));
  EXPECT_FALSE(t.system.has_body(b));
  t.system.run(10);
  // Free fall: z = -g t^2 / 2 (velocity Verlet is exact for constant acceleration).
  const double T = t.system.time_s();
  EXPECT_NEAR(t.system.position(a).z(), -0.5 * 9.81 * T * T, 1e-12);
}

// A rate-filled bin is empty until its first particles are due: stepping it must not build lists
// over no spheres (a zero contact range once sized the grid's cells at 0 m). The sphere added
// after 100 empty steps then falls freely: z - z0 = -g t^2 / 2 from its own start (velocity
// Verlet is exact for constant acceleration).
TEST(Setup, AnEmptySystemStepsAndTakesParticlesLater) {
  auto t = testing::make_system({.surface_energy_J_per_m2 = 5.0, .normal = NormalLaw::jkr}, {0, 0, -9.81});
  t.system.add_box({-0.1, -0.1, -1}, {0.1, 0.1, 0.1}, t.steel);
  t.system.set_time_step(1e-5);
  t.system.run(100);
  EXPECT_EQ(t.system.body_count(), 0u);
  const double t0 = t.system.time_s();
  const BodyId a = t.system.add_sphere({0, 0, 0}, kR, t.soil);
  t.system.run(100);
  const double T = t.system.time_s() - t0;
  EXPECT_NEAR(t0, 100 * 1e-5, 1e-15);
  EXPECT_NEAR(t.system.position(a).z(), -0.5 * 9.81 * T * T, 1e-12);
}

// Spheres rolling on a floor under gravity tilted 20 deg (friction loads each contact's shear
// spring) never touch one another, so each one's motion depends on its own floor contact and
// its history alone: removing every other one must leave the others' motion exactly as in a
// system that never had them. (The removal once shifted the spheres under lists indexed by
// position, so the next rebuild carried the history under the wrong tags, or read past the end.)
TEST(Setup, RemovingBodiesKeepsTheOthersContactHistory) {
  const double g = 9.81, tilt = 20 * std::numbers::pi / 180;
  const Vec3 gravity(g * std::sin(tilt), 0, -g * std::cos(tilt));
  auto roll = [&](bool with_others) {
    auto t = testing::make_system({.restitution = 0.2, .static_friction = 0.5, .rolling_friction = 0}, gravity);
    t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
    std::vector<BodyId> kept, others;
    for (int k = 0; k < 8; ++k) {
      // Sizes differ, so do the springs' loads, and a history carried to another sphere shows.
      const double y = 4 * kR * k, v = 0.01 * k, r = kR * (1 + 0.05 * k);
      if (k % 2 == 1 && !with_others) continue;
      const BodyId b = t.system.add_sphere({0, y, r}, r, t.soil, {v, 0, 0}, {0, v / r, 0});
      (k % 2 == 0 ? kept : others).push_back(b);
    }
    t.system.set_time_step(0.2 * t.system.rayleigh_time_step());
    t.system.run(3000);
    t.system.remove_bodies(
        [&](const BodyState& b) { return std::find(others.begin(), others.end(), b.id) != others.end(); });
    t.system.run(3000);
    std::vector<Vec3> x;
    for (BodyId b : kept) x.push_back(t.system.position(b));
    return x;
  };
  const auto with = roll(true), without = roll(false);
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t i = 0; i < with.size(); ++i) EXPECT_LT((with[i] - without[i]).norm(), 1e-15) << "sphere " << i;
}

}  // namespace
}  // namespace draftlab::dem
