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

namespace {

std::vector<double> ar1(double phi, double sd, std::size_t n, std::uint64_t seed, double slope = 0,
                        double level = 100) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, sd);
  std::vector<double> x(n);
  double a = 0;
  for (std::size_t i = 0; i < n; ++i) x[i] = level + slope * static_cast<double>(i) + (a = phi * a + e(rng));
  return x;
}

}  // namespace

TEST(SteadyState, IntegratedAutocorrelationTimeOfAr1) {
  // AR(1): tau_int = (1 + phi) / (2 (1 - phi)) (Sokal 1997): 0.5 for white noise, 9.5 for phi 0.9.
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.0, 1.0, 20000, 1)), 0.5, 0.1);
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.9, 1.0, 20000, 2)), 9.5, 9.5 * 0.2);
  // About its line: a trend is not correlation (white noise on a ramp stays 0.5).
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.0, 1.0, 20000, 3, 0.01)), 0.5, 0.1);
}

TEST(SteadyState, SlowStationaryNoiseIsNotTakenForADrift) {
  // AR(1), phi 0.94 (tau_int 16 samples), on a constant level, 150 samples (a DEM pass's
  // window: 0.3 s at 2 ms): stationary, so a window must be found. The batches of a third (8
  // samples) are shorter than the correlation, which made the thirds' standard errors too small
  // and the plateau look like a drift. At 4 standard errors a stationary series is refused in
  // well under 1 in 40 seeds (normal tail 6e-5, widened by the estimate's own error); allow 2.
  int refused = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    // Level 300: the stationary sd (10 / sqrt(1 - phi^2) = 29) makes the thirds differ by more
    // than the test's 5 % floor, so only the standard error decides.
    const auto f = ar1(0.94, 10.0, 150, 100 + seed, 0, 300);
    std::vector<double> t(f.size());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.002 * static_cast<double>(i);
    if (!find_steady_window(t, f).window) ++refused;
  }
  EXPECT_LE(refused, 2);
}
