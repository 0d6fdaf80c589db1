#include "draftlab/scenario/optimiser.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "draftlab/scenario/calibration.hpp"

using namespace draftlab::scenario;

TEST(NelderMead, FindsTheMinimumOfAQuadraticInTheBox) {
  // f = sum (x_i - c_i)^2, minimum at c (analytic).
  const std::vector<double> c = {0.3, 0.7, 0.55, 0.2};
  auto f = [&](const std::vector<double>& x) {
    double s = 0;
    for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - c[i]) * (x[i] - c[i]);
    return s;
  };
  NelderMeadOptions o;
  o.max_evaluations = 600;
  o.f_tolerance = 1e-14;
  const auto r = nelder_mead(f, {0.5, 0.5, 0.5, 0.5}, o);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(r.x[i], c[i], 1e-3);
  EXPECT_LE(r.evaluations, 600);
}

TEST(NelderMead, SolvesRosenbrockScaledIntoTheBox) {
  // Rosenbrock's valley, minimum (1, 1) mapped to (0.6, 0.6) by x = 5u - 2 (analytic minimum).
  auto f = [](const std::vector<double>& u) {
    const double x = 5 * u[0] - 2, y = 5 * u[1] - 2;
    return (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
  };
  NelderMeadOptions o;
  o.max_evaluations = 2000;
  o.f_tolerance = 1e-16;
  o.x_tolerance = 1e-10;
  o.initial_step = 0.1;
  const auto r = nelder_mead(f, {0.2, 0.5}, o);
  EXPECT_NEAR(r.x[0], 0.6, 2e-3);
  EXPECT_NEAR(r.x[1], 0.6, 2e-3);
}

TEST(NelderMead, StaysInsideTheUnitBox) {
  // Unconstrained minimum at (-1, 2); in the box it is at the corner (0, 1).
  auto f = [](const std::vector<double>& x) { return (x[0] + 1) * (x[0] + 1) + (x[1] - 2) * (x[1] - 2); };
  const auto r = nelder_mead(f, {0.5, 0.5}, {.max_evaluations = 200});
  for (const auto& e : r.history)
    for (double v : e.x) EXPECT_TRUE(v >= 0 && v <= 1);
  EXPECT_NEAR(r.x[0], 0.0, 1e-3);
  EXPECT_NEAR(r.x[1], 1.0, 1e-3);
}

// Each evaluation is a DEM run of minutes: the budget holds while the first simplex is still being
// built (--max-runs 1 once ran the five simulations of a four-parameter simplex).
TEST(NelderMead, KeepsToTheBudgetWhileBuildingTheSimplex) {
  int calls = 0;
  auto f = [&](const std::vector<double>& x) {
    ++calls;
    return x[0] + x[1] + x[2] + x[3];
  };
  const auto r = nelder_mead(f, {0.5, 0.5, 0.5, 0.5}, {.max_evaluations = 2});
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.evaluations, 2);
}

// And past it: a reflection that used the last run is not followed by an expansion or a
// contraction (`calibrate --max-runs 6` once ran seven DEM simulations). Every budget from 1 to 40
// on a quadratic (many expansions from a far start) and on Rosenbrock (many contractions).
TEST(NelderMead, KeepsToTheBudgetAfterTheSimplexIsBuilt) {
  auto quadratic = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += (v - 0.9) * (v - 0.9);
    return s;
  };
  auto rosenbrock = [](const std::vector<double>& u) {
    const double x = 5 * u[0] - 2, y = 5 * u[1] - 2;
    return (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
  };
  for (int budget = 1; budget <= 40; ++budget) {
    int calls = 0;
    auto counted = [&](auto& g) {
      return [&](const std::vector<double>& x) {
        ++calls;
        return g(x);
      };
    };
    NelderMeadOptions o{.max_evaluations = budget, .f_tolerance = 0, .x_tolerance = 0};
    const auto q = nelder_mead(counted(quadratic), {0.05, 0.05, 0.05, 0.05}, o);
    EXPECT_EQ(calls, budget) << "quadratic, budget " << budget;
    EXPECT_EQ(q.evaluations, budget);
    calls = 0;
    const auto r = nelder_mead(counted(rosenbrock), {0.2, 0.5}, o);
    EXPECT_EQ(calls, budget) << "rosenbrock, budget " << budget;
    EXPECT_EQ(r.history.size(), static_cast<std::size_t>(budget));
  }
}

TEST(Calibration, ReachesATargetAngleInFarFewerRunsThanTheGrid) {
  // A smooth stand-in for the DEM: angle rising with static and rolling friction and surface
  // energy, falling with restitution. Its form is arbitrary; what is tested is that the search
  // meets the target within tolerance and needs fewer runs than Appendix C's 94.
  auto angle = [](const ContactParameters& p) {
    return 8 + 40 * p.static_friction + 90 * p.rolling_friction + 0.3 * p.surface_energy_J_per_m2 -
           10 * p.restitution;
  };
  CalibrationSearch s;
  s.start = {};  // thesis Table 5.10 values: angle(start) = 8 + 16 + 5.4 + 1.5 - 2 = 28.9
  s.target_deg = 34.0;
  const auto out = calibrate_repose(angle, s);
  EXPECT_TRUE(out.converged);
  EXPECT_NEAR(angle(out.best), 34.0, 0.5);
  EXPECT_LT(out.runs.size(), 30u);
  // The search stays in the Appendix C box.
  EXPECT_GE(out.best.static_friction, 0.2);
  EXPECT_LE(out.best.static_friction, 0.6);
}

TEST(Calibration, UnreachableTargetIsReportedNotFaked) {
  auto angle = [](const ContactParameters& p) { return 10 + 10 * p.static_friction; };  // at most 16 in the box
  CalibrationSearch s;
  s.target_deg = 34.0;
  s.max_simulations = 25;
  const auto out = calibrate_repose(angle, s);
  EXPECT_FALSE(out.converged);
  EXPECT_LE(out.runs.size(), 25u);
  EXPECT_NEAR(out.angle_deg, 16.0, 0.5);  // the best it found, at the box's edge mu_s = 0.6
}

TEST(Calibration, GridKeepsTheFirstRunNearestTheTargetAndWritesEveryRun) {
  // A stand-in for the DEM: angle = 100 * static friction, so rows at mu_s 0.3, 0.36, 0.32 give
  // 30, 36, 32 deg. Target 34: 36 and 32 are both 2 deg off and the first of them (36) is kept.
  auto angle = [](const ContactParameters& p) { return 100 * p.static_friction; };
  std::vector<GridRow> rows(3);
  const double mu[] = {0.3, 0.36, 0.32};
  for (int i = 0; i < 3; ++i) {
    rows[i].sim_no = i + 1;
    rows[i].parameters.static_friction = mu[i];
  }
  rows[0].thesis_angle_deg = 31.5;
  std::vector<int> seen;
  const auto out = calibrate_grid(angle, rows, 34.0, [&](const GridRun& r) { seen.push_back(r.row.sim_no); });
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  ASSERT_EQ(out.runs.size(), 3u);
  EXPECT_EQ(out.best.static_friction, 0.36);
  EXPECT_DOUBLE_EQ(out.angle_deg, 36.0);
  // Table 5.10's other parameters as given: gamma 5, e 0.2, mu_r 0.06; "sticky" without an angle.
  EXPECT_EQ(grid_csv_line(out.runs[0]), "1,5,0.2,0.3,0.06,31.5,30.00\n");
  EXPECT_EQ(grid_csv_line(out.runs[1]), "2,5,0.2,0.36,0.06,sticky,36.00\n");
  EXPECT_EQ(grid_csv_header().rfind("sim_no,", 0), 0u);
}
