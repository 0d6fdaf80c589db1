#include "draftlab/scenario/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace draftlab::scenario;

namespace {

struct Series {
  std::vector<double> t, f;
};

// A first-order rise to a plateau (the tine entering the bed), then optionally a fall (leaving):
// f = level (1 - exp(-t/tau)) + noise. Analytically the transient is within 1 % of the level
// after 4.6 tau, so a detector must not start its window before ~2 tau nor much after ~8 tau.
Series rise_plateau_fall(double level, double tau_s, double noise_sd, double fall_at_s, std::uint64_t seed) {
  Series s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  const double dt = 0.001;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * dt;
    double f = level * (1 - std::exp(-t / tau_s));
    if (t > fall_at_s) f *= std::exp(-(t - fall_at_s) / (tau_s / 2));
    s.t.push_back(t);
    s.f.push_back(f + noise(rng));
  }
  return s;
}

}  // namespace

TEST(SteadyState, FindsThePlateauAfterAFirstOrderRise) {
  const double level = 250, tau = 0.2;
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Series s = rise_plateau_fall(level, tau, 10.0, 1e9, seed);
    const auto r = find_steady_window(s.t, s.f);
    ASSERT_TRUE(r.window) << r.reason;
    EXPECT_GT(r.window->t_begin_s, 2 * tau);  // not inside the rise (86 % of the level at 2 tau)
    EXPECT_LT(r.window->t_begin_s, 8 * tau);  // nor wasting most of the plateau
    // Nothing to cut at the end; MSER may trim a few batches of pure noise (at most 5 %).
    EXPECT_GE(r.window->end, s.f.size() * 95 / 100);
    EXPECT_NEAR(r.window->mean, level, 2.0);
    covered += r.window->ci_low <= level && r.window->ci_high >= level;
  }
  // The plateau's mean is the level; a 95 % interval should hold it in about 19 of 20 seeds
  // (binomial: 17 or more with probability 0.98).
  EXPECT_GE(covered, 17);
}

TEST(SteadyState, CutsTheExitTransientToo) {
  const double level = 100, tau = 0.15, fall = 3.0;
  const Series s = rise_plateau_fall(level, tau, 3.0, fall, 7);
  const auto r = find_steady_window(s.t, s.f);
  ASSERT_TRUE(r.window) << r.reason;
  EXPECT_GT(r.window->t_begin_s, 2 * tau);
  // The fall starts at 3.0 s; 0.05 s later the signal is 18 % down (time constant tau/2 = 0.075 s).
  EXPECT_LT(r.window->t_end_s, fall + 0.05);
  EXPECT_GT(r.window->t_end_s, fall - 0.5);
  EXPECT_NEAR(r.window->mean, level, 1.0);
}

TEST(SteadyState, AutocorrelatedNoiseWidensTheInterval) {
  // AR(1) noise with phi = 0.95: the variance of the mean is (1+phi)/(1-phi) = 39 times the white
  // case, so a naive interval would be ~6 times too narrow. Batch means must cover the level in
  // most seeds (95 % nominal; allow 2 misses in 20).
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> e(0.0, 1.0);
    std::vector<double> t, f;
    double a = 0;
    for (int i = 0; i < 5000; ++i) {
      a = 0.95 * a + e(rng);
      t.push_back(i * 0.001);
      f.push_back(50 + a);
    }
    const auto r = find_steady_window(t, f);
    ASSERT_TRUE(r.window) << r.reason;
    covered += (r.window->ci_low <= 50 && r.window->ci_high >= 50);
  }
  EXPECT_GE(covered, 18);
}

TEST(SteadyState, ARampHasNoSteadyState) {
  std::vector<double> t, f;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> e(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    t.push_back(i * 0.001);
    f.push_back(10 + 0.05 * i + e(rng));  // rises from 10 to 160: no plateau anywhere
  }
  const auto r = find_steady_window(t, f);
  EXPECT_FALSE(r.window);
  EXPECT_NE(r.reason.find("no steady plateau"), std::string::npos) << r.reason;
}

TEST(SteadyState, TooShortASeriesIsRefused) {
  std::vector<double> t = {0, 1, 2}, f = {1, 1, 1};
  const auto r = find_steady_window(t, f);
  EXPECT_FALSE(r.window);
  EXPECT_NE(r.reason.find("too short"), std::string::npos);
}

TEST(SteadyState, MserKeepsAStationarySeriesWhole) {
  // White noise has no transient: MSER's statistic is smallest with (nearly) nothing cut.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<double> f(2000);
  for (double& v : f) v = e(rng);
  EXPECT_LT(mser_truncation(f, 5), 400u);
}

TEST(SteadyState, BatchMeansOfAConstantHaveZeroWidth) {
  std::vector<double> f(100, 3.5);
  const auto m = batch_means_interval(f, 10, 0.95);
  EXPECT_DOUBLE_EQ(m.mean, 3.5);
  EXPECT_DOUBLE_EQ(m.low, 3.5);
  EXPECT_DOUBLE_EQ(m.high, 3.5);
}
