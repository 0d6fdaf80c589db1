#include "draftlab/scenario/heap_angle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace draftlab::scenario;

namespace {

struct Heap {
  std::vector<Eigen::Vector3d> c;
  std::vector<double> r;
};

// A cone of known angle built of spheres: columns on a square grid of pitch 2R, each stacked
// with pitch 2R up to the cone's surface z = H - tan(angle) rho. The top surface is a staircase
// whose steps follow the cone, so the fitted flank recovers the angle to within the staircase's
// resolution (R over the flank's length).
Heap cone(double angle_deg, double radius, double base_radius, double jitter, std::uint64_t seed) {
  Heap h;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-jitter, jitter);
  const double slope = std::tan(angle_deg * std::numbers::pi / 180);
  const double H = slope * base_radius;
  const double pitch = 2 * radius;
  const int n = static_cast<int>(base_radius / pitch) + 1;
  for (int ix = -n; ix <= n; ++ix)
    for (int iy = -n; iy <= n; ++iy) {
      const double x = ix * pitch + j(rng), y = iy * pitch + j(rng);
      const double top = H - slope * std::hypot(x, y);
      for (double z = radius; z + radius <= std::max(top, 2 * radius); z += pitch) {
        h.c.emplace_back(x, y, z);
        h.r.push_back(radius);
      }
    }
  return h;
}

// A flat-topped heap (what a cohesive column slumps into): the cone of cone() cut off at
// plateau_m, with the columns within pit_radius_m of the axis 40 % as high as the plateau.
Heap mesa(double angle_deg, double radius, double base_radius, double plateau_m, double pit_radius_m) {
  Heap h;
  const double slope = std::tan(angle_deg * std::numbers::pi / 180);
  const double pitch = 2 * radius;
  const int n = static_cast<int>(base_radius / pitch) + 1;
  for (int ix = -n; ix <= n; ++ix)
    for (int iy = -n; iy <= n; ++iy) {
      const double x = ix * pitch, y = iy * pitch, rho = std::hypot(x, y);
      double top = std::min(plateau_m, slope * (base_radius - rho));
      if (rho < pit_radius_m) top = 0.4 * plateau_m;
      for (double z = radius; z + radius <= std::max(top, 2 * radius); z += pitch) {
        h.c.emplace_back(x, y, z);
        h.r.push_back(radius);
      }
    }
  return h;
}

}  // namespace

TEST(HeapAngle, RecoversTheAngleOfSyntheticCones) {
  for (double angle : {20.0, 30.0, 34.0, 40.0}) {
    const Heap h = cone(angle, 0.002, 0.1, 0.0003, 42);
    const HeapAngle a = measure_heap_angle(h.c, h.r, {.apex_xy = Eigen::Vector2d(0, 0)});
    EXPECT_NEAR(a.mean_deg, angle, 1.5) << angle;  // staircase resolution (see cone())
    EXPECT_LT(a.spread_deg, 2.0) << angle;
    EXPECT_EQ(a.fitted_azimuths, 8);
  }
}

TEST(HeapAngle, FromTheToeRecoversConesToo) {
  for (double angle : {20.0, 30.0, 34.0, 40.0}) {
    const Heap h = cone(angle, 0.002, 0.1, 0.0003, 42);
    const HeapAngle a = measure_heap_angle(h.c, h.r, {.flank = Flank::from_toe, .apex_xy = Eigen::Vector2d(0, 0)});
    EXPECT_NEAR(a.mean_deg, angle, 1.5) << angle;  // staircase resolution (see cone())
    EXPECT_EQ(a.fitted_azimuths, 8);
  }
}

TEST(HeapAngle, FromTheToeReadsAMesasFlankWhereTheHeightBandReadsLow) {
  // A 35 deg flank 40 mm high around a plateau, with a low central cell as the repose test's heaps
  // have (docs/studies/2026-12-12-fast-repose-calibration.md): the band takes the pit in and reads the angle low; from the
  // toe inwards the fit stops at the plateau's edge.
  const Heap h = mesa(35.0, 0.002, 0.1, 0.04, 0.005);
  const HeapAngle toe = measure_heap_angle(h.c, h.r, {.flank = Flank::from_toe, .apex_xy = Eigen::Vector2d(0, 0)});
  const HeapAngle band = measure_heap_angle(h.c, h.r, {.apex_xy = Eigen::Vector2d(0, 0)});
  EXPECT_NEAR(toe.mean_deg, 35.0, 1.5);  // staircase resolution (see cone())
  EXPECT_LT(band.mean_deg, toe.mean_deg - 3.0);
}

TEST(HeapAngle, FindsTheApexWithoutBeingTold) {
  Heap h = cone(30.0, 0.002, 0.08, 0.0002, 5);
  for (auto& c : h.c) c += Eigen::Vector3d(0.3, -0.2, 0);
  const HeapAngle a = measure_heap_angle(h.c, h.r);
  EXPECT_NEAR(a.apex_xy.x(), 0.3, 0.005);
  EXPECT_NEAR(a.apex_xy.y(), -0.2, 0.005);
  EXPECT_NEAR(a.mean_deg, 30.0, 1.5);
}

TEST(HeapAngle, AnUnevenHeapShowsItsSpread) {
  // Steeper on the +x side (cone of 40 deg) than elsewhere (25 deg): the spread over azimuths
  // must show it, which a single protractor reading would hide.
  Heap steep = cone(40.0, 0.002, 0.1, 0.0, 1), shallow = cone(25.0, 0.002, 0.1, 0.0, 1);
  Heap mixed;
  for (std::size_t i = 0; i < steep.c.size(); ++i)
    if (steep.c[i].x() > 0) mixed.c.push_back(steep.c[i]), mixed.r.push_back(steep.r[i]);
  for (std::size_t i = 0; i < shallow.c.size(); ++i)
    if (shallow.c[i].x() <= 0) mixed.c.push_back(shallow.c[i]), mixed.r.push_back(shallow.r[i]);
  const HeapAngle a = measure_heap_angle(mixed.c, mixed.r, {.apex_xy = Eigen::Vector2d(0, 0)});
  EXPECT_GT(a.spread_deg, 3.0);
}

TEST(HeapAngle, ASingleLayerIsFlat) {
  Heap h;
  for (int ix = -20; ix <= 20; ++ix)
    for (int iy = -20; iy <= 20; ++iy) {
      h.c.emplace_back(ix * 0.004, iy * 0.004, 0.002);
      h.r.push_back(0.002);
    }
  const HeapAngle a = measure_heap_angle(h.c, h.r);
  EXPECT_LT(a.mean_deg, 1.0);
}

TEST(HeapAngle, MismatchedInputIsRefused) {
  std::vector<Eigen::Vector3d> c(3, Eigen::Vector3d::Zero());
  std::vector<double> r(2, 0.01);
  EXPECT_THROW(measure_heap_angle(c, r), std::invalid_argument);
}
