// The EEPA normal law (contact/normal/eepa.hpp) against its closed-form curve (Thakur, Morrissey,
// Sun, Chen & Ooi 2014, Granular Matter 16, eqs. for f_hys with the maximum overlap: loading
// k1 d^n, un/reloading k2 (d^n - lambda_p d_max^n), adhesive -k_adh d^chi, less f0), the energy a
// load-unload cycle dissipates (the area of that loop, integrated by hand below), and a pair of
// spheres pulled apart in the engine (the most attractive force and where it ends).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/contact/model.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

struct Law {
  double k1, lambda_p, k_adh, f0, n, chi;
  double k2() const { return k1 / (1 - lambda_p); }
  Interaction interaction() const {
    Interaction in{.restitution = 1.0, .static_friction = 0.0};
    in.normal = NormalLaw::eepa;
    in.eepa = {.loading_stiffness = k1, .plasticity_ratio = lambda_p, .adhesive_stiffness = k_adh,
               .constant_pull_off_N = f0, .exponent = n, .adhesion_exponent = chi};
    return in;
  }
};

// The curve as Thakur et al. write it, with the largest overlap so far as the state (valid for
// paths that do not reload after reaching the adhesive branch, which moves the plastic overlap).
struct ClosedForm {
  Law law;
  double d_max = 0;
  double force(double d) {
    if (d <= 0) return 0;
    if (d >= d_max) {
      d_max = d;
      return law.k1 * std::pow(d, law.n) - law.f0;
    }
    const double line = law.k2() * (std::pow(d, law.n) - law.lambda_p * std::pow(d_max, law.n));
    return std::max(line, -law.k_adh * std::pow(d, law.chi)) - law.f0;
  }
};

// The engine's law at one overlap of a sphere pair at rest (no dashpot: e = 1, no friction).
struct Driven {
  PairCoefficients c;
  Vec3 shear = Vec3::Zero(), roll = Vec3::Zero();
  std::uint8_t touching = 0;
  double plastic = 0;
  double force(double d) {
    const double R = 0.004;
    contact::Geometry g{.n = Vec3::UnitX(), .overlap = d, .r_eff = R / 2, .m_eff = 1e-3, .arm_i = R - d / 2,
                        .arm_j = R - d / 2, .v_rel = Vec3::Zero(), .omega_i = Vec3::Zero(),
                        .omega_j = Vec3::Zero(), .wall = false, .radius_i = R, .radius_j = R,
                        .dist = 2 * R - d, .inv_dist = 1 / (2 * R - d)};
    return contact::evaluate(c, g, {&shear, &roll, &touching, &plastic}, 1e-6).normal_force;
  }
};

Driven driven(const Law& law) { return {pair_coefficients(testing::soil(), testing::soil(), law.interaction())}; }

// Linear (n = chi = 1, Luding-like), Hertz-like (3/2) and mixed branches; k1 in N/m^n etc.
const Law kLinear{1e4, 0.6, 5e3, 0.01, 1.0, 1.0};
const Law kHertzLike{2e6, 0.5, 1e6, 0.005, 1.5, 1.5};
const Law kMixed{2e6, 0.3, 3e3, 0.0, 1.5, 1.0};

TEST(Eepa, ForceFollowsTheClosedFormLoadUnloadReloadCurve) {
  for (const Law& law : {kLinear, kHertzLike, kMixed}) {
    Driven e = driven(law);
    ClosedForm ref{law};
    const double d1 = 1e-4;
    // Load to d1, unload to 0.62 d1 (above where the line meets the adhesive branch), reload to
    // d1 (back up the same line), load on to 2 d1, unload to 0.
    std::vector<double> path;
    auto leg = [&](double from, double to) {
      for (int k = 1; k <= 400; ++k) path.push_back(from + (to - from) * k / 400.0);
    };
    leg(0, d1), leg(d1, 0.62 * d1), leg(0.62 * d1, d1), leg(d1, 2 * d1), leg(2 * d1, 1e-12);
    const double scale = law.k1 * std::pow(2 * d1, law.n);
    int on_line = 0, adhesive = 0;
    for (double d : path) {
      const double expect = ref.force(d);
      EXPECT_NEAR(e.force(d), expect, 1e-12 * scale) << "n " << law.n << " chi " << law.chi << " delta " << d;
      if (d < ref.d_max) (expect + law.f0 > -law.k_adh * std::pow(d, law.chi) ? on_line : adhesive)++;
    }
    EXPECT_GT(on_line, 100);   // the path visits every branch
    EXPECT_GT(adhesive, 10);
  }
}

// Unloaded onto the adhesive branch and reloaded, a contact leaves along a k2 line through the
// point where it turned (Thakur et al. 2014; LIGGGHTS's newDeltaMax): the plastic overlap then
// satisfies k2 (d_a^n - d_p^n) = -k_adh d_a^chi.
TEST(Eepa, ReloadingFromTheAdhesiveBranchLeavesFromTheTurningPoint) {
  for (const Law& law : {kLinear, kHertzLike}) {
    Driven e = driven(law);
    const double d1 = 1e-4, d_a = 0.2 * d1;
    for (int k = 1; k <= 100; ++k) e.force(d1 * k / 100);
    for (int k = 99; k >= 20; --k) e.force(d1 * k / 100);
    const double f_a = e.force(d_a);
    EXPECT_NEAR(f_a, -law.k_adh * std::pow(d_a, law.chi) - law.f0, 1e-12);  // on the adhesive branch
    const double dpn = std::pow(d_a, law.n) + law.k_adh * std::pow(d_a, law.chi) / law.k2();
    for (double d : {0.25 * d1, 0.3 * d1, 0.35 * d1}) {
      const double expect = law.k2() * (std::pow(d, law.n) - dpn) - law.f0;
      ASSERT_LT(expect, law.k1 * std::pow(d, law.n) - law.f0);  // still below the loading curve
      EXPECT_NEAR(e.force(d), expect, 1e-9 * std::abs(expect)) << "n " << law.n << " delta " << d;
    }
  }
}

// Thakur et al.: the unloading line meets the adhesive branch at d_min, where the pull-off is
// largest; for n = chi, d_min^n = k2 d_p^n / (k2 + k_adh) with d_p^n = lambda_p d_max^n.
double pull_off_N(const Law& law, double d_max) {
  const double dpn = law.lambda_p * std::pow(d_max, law.n);
  return law.k_adh * law.k2() * dpn / (law.k2() + law.k_adh) + law.f0;
}

TEST(Eepa, PullOffGrowsWithThePlasticOverlap) {
  for (const Law& law : {kLinear, kHertzLike}) {
    double previous = 0;
    for (double d_max : {2e-5, 5e-5, 1e-4, 2e-4}) {
      Driven e = driven(law);
      for (int k = 1; k <= 200; ++k) e.force(d_max * k / 200);
      double most = 0;
      for (int k = 19999; k >= 1; --k) most = std::min(most, e.force(d_max * k / 20000));
      const double expect = pull_off_N(law, d_max);
      EXPECT_NEAR(-most, expect, 1e-3 * expect) << "n " << law.n << " d_max " << d_max;
      EXPECT_GT(-most, previous);
      previous = -most;
    }
  }
}

// Energy lost in one cycle 0 -> d_max -> 0: the work of loading, k1 d_max^(n+1)/(n+1), less the
// work given back along the k2 line (d_max to d_min) and the adhesive branch (d_min to 0):
//   k2 [(d_max^(n+1) - d_min^(n+1))/(n+1) - d_p^n (d_max - d_min)] - k_adh d_min^(chi+1)/(chi+1).
// f0 is pulled through the same overlap both ways and cancels. Checked against the trapezoid sum
// of F d(delta) along the driven path (error O(h^2), 2e4 steps a leg).
TEST(Eepa, EnergyDissipatedPerCycleIsTheAreaOfTheLoop) {
  for (const Law& law : {kLinear, kHertzLike}) {
    const double d_max = 1e-4, n = law.n, k2 = law.k2();
    const double dpn = law.lambda_p * std::pow(d_max, n);
    const double d_min = std::pow(k2 * dpn / (k2 + law.k_adh), 1 / n);
    const double loading = law.k1 * std::pow(d_max, n + 1) / (n + 1);
    const double back = k2 * ((std::pow(d_max, n + 1) - std::pow(d_min, n + 1)) / (n + 1) - dpn * (d_max - d_min)) -
                        law.k_adh * std::pow(d_min, law.chi + 1) / (law.chi + 1);
    const double expect = loading - back;
    Driven e = driven(law);
    double work = 0, d_prev = 0, f_prev = 0;  // work done on the contact, sum of F d(delta)
    auto to = [&](double d) {
      const double f = e.force(d);
      if (d_prev > 0) work += 0.5 * (f + f_prev) * (d - d_prev);
      d_prev = d, f_prev = f;
    };
    const int steps = 20000;
    for (int k = 1; k <= steps; ++k) to(d_max * k / steps);
    for (int k = steps - 1; k >= 1; --k) to(d_max * k / steps);
    to(1e-300);  // the last sliver down to touching, on the adhesive branch (-k_adh d^chi -> 0)
    EXPECT_GT(expect, 0.2 * loading);  // a real loss, not rounding
    EXPECT_NEAR(work, expect, 2e-4 * expect) << "n " << n;
  }
}

// An elastic law (lambda_p = 0, k2 = k1, no adhesion) gives back what it took.
TEST(Eepa, ZeroPlasticityRatioIsElastic) {
  const Law law{1e4, 0.0, 0.0, 0.0, 1.0, 1.0};
  Driven e = driven(law);
  for (int k = 1; k <= 100; ++k) e.force(1e-4 * k / 100);
  EXPECT_NEAR(e.force(5e-5), law.k1 * 5e-5, 1e-12);
}

// Two spheres pressed together to d_max and pulled apart slowly (prescribed velocities): the
// engine's force on the pair follows the closed form at each step's overlap, the most
// attractive force is the pull-off of the formula above, and the contact ends as the surfaces
// part (the law's reach is 0), where the adhesive branch has come back to -f0.
TEST(Eepa, PairPressedAndPulledApartFollowsTheCurveAndLetsGoAtTouching) {
  for (const Law& law : {kLinear, kHertzLike}) {
    auto t = testing::make_system(law.interaction());
    const double R = 0.004, v = 2e-3, d_max = 1e-4;
    const BodyId a = t.system.add_sphere({-R, 0, 0}, R, t.soil);
    const BodyId b = t.system.add_sphere({R, 0, 0}, R, t.soil);
    t.system.set_prescribed_velocity(a, {0.5 * v, 0, 0});
    t.system.set_prescribed_velocity(b, {-0.5 * v, 0, 0});
    t.system.set_time_step(0.05 * t.system.rayleigh_time_step());
    ClosedForm ref{law};
    auto overlap = [&] { return 2 * R - (t.system.position(b) - t.system.position(a)).norm(); };
    const double scale = law.k1 * std::pow(d_max, law.n);
    double most = 0, last_force = 0, last_overlap = 0;
    bool reversed = false;
    long steps_in_contact = 0;
    for (long i = 0; i < 200000; ++i) {
      t.system.step();
      const double d = overlap();
      if (!reversed && d >= d_max) {
        t.system.set_prescribed_velocity(a, {-0.5 * v, 0, 0});
        t.system.set_prescribed_velocity(b, {0.5 * v, 0, 0});
        reversed = true;
      }
      if (t.system.contact_count() == 0) {
        if (reversed) break;
        continue;
      }
      ++steps_in_contact;
      const double f = t.system.contact_force(b).x();  // on b, +x = repulsive
      ASSERT_NEAR(f, ref.force(d), 1e-9 * scale) << "step " << i << " overlap " << d;
      most = std::min(most, f);
      last_force = f, last_overlap = d;
    }
    ASSERT_TRUE(reversed);
    EXPECT_GT(steps_in_contact, 1000);
    const double expect = pull_off_N(law, ref.d_max);
    EXPECT_NEAR(-most, expect, 2e-3 * expect) << "n " << law.n;
    // The last contact step lies within one step's travel of touching.
    const double travel = v * t.system.time_step_s();
    EXPECT_GT(last_overlap, 0.0);
    EXPECT_LT(last_overlap, 1.01 * travel);
    EXPECT_NEAR(last_force, -law.f0 - law.k_adh * std::pow(last_overlap, law.chi), 1e-9 * scale);
    EXPECT_GT(overlap(), -1.01 * travel);  // ended at the first step past touching
  }
}

// The same law on a wall (the sphere's radius as R*, the plane's own plastic-overlap column): a
// sphere pressed onto a plane and drawn back follows the closed form step by step.
TEST(Eepa, SpherePressedOntoAWallFollowsTheCurve) {
  const Law law = kHertzLike;
  auto t = testing::make_system(law.interaction());
  const double R = 0.004, v = 1e-3, d_max = 8e-5;
  const int floor = t.system.add_plane({{0, 0, 0}, {0, 0, 1}}, t.steel);
  const BodyId s = t.system.add_sphere({0, 0, R}, R, t.soil);
  t.system.set_prescribed_velocity(s, {0, 0, -v});
  t.system.set_time_step(0.05 * t.system.rayleigh_time_step());
  ClosedForm ref{law};
  bool reversed = false;
  long in_contact = 0;
  for (long i = 0; i < 100000; ++i) {
    t.system.step();
    const double d = R - t.system.position(s).z();
    if (!reversed && d >= d_max) {
      t.system.set_prescribed_velocity(s, {0, 0, v});
      reversed = true;
    }
    if (t.system.surface_contact_count() == 0) {
      if (reversed) break;
      continue;
    }
    ++in_contact;
    const double on_floor = -t.system.surface_load(floor).force.z();  // the sphere pushes the floor down
    ASSERT_NEAR(on_floor, ref.force(d), 1e-9 * law.k1 * std::pow(d_max, law.n)) << "step " << i;
  }
  EXPECT_TRUE(reversed);
  EXPECT_GT(in_contact, 1000);
}

// The plastic overlap is per-contact history: it survives a list rebuild (with reordering) and a
// checkpoint, so that unloading after either follows the unloading line, bit for bit as without.
TEST(Eepa, PlasticOverlapSurvivesRebuildAndCheckpoint) {
  const Law law = kLinear;
  auto make = [&] {
    auto t = testing::make_system(law.interaction());
    const double R = 0.004;
    t.system.add_sphere({-R - 0.001, 0, 0}, R, t.soil);
    t.system.add_sphere({R + 0.001, 0, 0}, R, t.soil);  // placeholders far from the pair
    const BodyId a = t.system.add_sphere({-R, 0.02, 0}, R, t.soil);
    const BodyId b = t.system.add_sphere({R, 0.02, 0}, R, t.soil);
    t.system.set_prescribed_velocity(a, {1e-3, 0, 0});
    t.system.set_prescribed_velocity(b, {-1e-3, 0, 0});
    t.system.set_time_step(0.05 * t.system.rayleigh_time_step());
    return std::make_tuple(std::move(t), a, b);
  };
  auto [straight, a, b] = make();
  straight.system.run(3000);  // loaded plastically
  const auto file = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / "eepa.dlckpt";
  straight.system.write_checkpoint(file);
  System restarted = System::read_checkpoint(file);
  for (System* s : {&straight.system, &restarted}) {
    s->set_prescribed_velocity(a, {-1e-3, 0, 0});
    s->set_prescribed_velocity(b, {1e-3, 0, 0});
  }
  restarted.request_rebuild();
  straight.system.run(500);
  restarted.run(500);
  const double f = straight.system.contact_force(b).x();
  EXPECT_EQ(f, restarted.contact_force(b).x());
  EXPECT_EQ(straight.system.position(b), restarted.position(b));
  // On the unloading line, well below the loading curve at this overlap.
  const double d = 0.008 - (straight.system.position(b) - straight.system.position(a)).norm();
  ASSERT_GT(d, 0.0);
  EXPECT_LT(f, law.k1 * d - law.f0 - 1e-3);
}

TEST(Eepa, OutOfRangeParametersNameTheirField) {
  Law bad = kLinear;
  bad.lambda_p = 1.0;
  try {
    pair_coefficients(testing::soil(), testing::soil(), bad.interaction());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plasticity"), std::string::npos);
  }
  bad = kLinear;
  bad.n = 2.0;
  EXPECT_THROW(pair_coefficients(testing::soil(), testing::soil(), bad.interaction()), InputError);
  Interaction both = kLinear.interaction();
  both.cohesion = Cohesion::sjkr;
  EXPECT_THROW(pair_coefficients(testing::soil(), testing::soil(), both), InputError);
}

}  // namespace
}  // namespace draftlab::dem
