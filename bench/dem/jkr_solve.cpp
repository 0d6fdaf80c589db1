// jkr_solve KEY=VALUE...
//
// The cost of the JKR normal law (docs/studies/2026-12-22-jkr-solve.md), one thread:
//  - solve: the law at n overlaps drawn uniformly from the critical overlap (pull-off side) to
//    overlap_pct % of R*, for a sphere pair (R* = R/2) and a sphere on a wall (R* = R), with the
//    `check` soil (G 1e7 Pa, nu 0.25, gamma 5 J/m2 scaled by (R / 4 mm)^2). It times the library's
//    law (contact::jkr_state) against a plain Newton solve from the asymptotic start (kept here as
//    the yardstick: the critical overlap, then Newton to a step of 1e-15 x) and prints ns per
//    contact for both and their largest difference in a and F.
//  - heap: one repose heap at a fidelity preset (`check` by default: about 300 cohesive spheres),
//    CPU s, sphere-steps and sphere-steps per CPU s.
//
//   jkr_solve [part=solve,heap] [n=200000] [repeats=20] [radius_mm=6] [overlap_pct=5]
//             [fidelity=check] [seed=1]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../scenario/key_value_args.hpp"
#include "draftlab/dem/contact/normal/jkr.hpp"
#include "draftlab/dem/material.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/repose.hpp"

using namespace draftlab;
using draftlab::bench::number;
using draftlab::bench::parse_args;

namespace {

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Solved {
  bool holds;
  double a;
  double force;
};

// The yardstick: the critical overlap from its closed form delta(a_c), then Newton on x^4/R - c x - delta
// from max((2 R delta)^(1/4), (2 c R)^(1/3)), right of the root, until the step is 1e-15 x.
Solved newton_from_asymptote(double E, double R, double gamma, double delta) {
  const double delta_c =
      dem::contact::jkr_overlap(E, R, gamma, dem::contact::jkr_critical_contact_radius(E, R, gamma));
  if (delta < delta_c) return {false, 0, 0};
  const double c = std::sqrt(2.0 * std::numbers::pi * gamma / E);
  double x = std::max(std::sqrt(std::sqrt(2.0 * R * std::max(delta, 0.0))), std::cbrt(2.0 * c * R));
  for (int it = 0; it < 50; ++it) {
    const double x3 = x * x * x;
    const double step = (x3 * x / R - c * x - delta) / (4.0 * x3 / R - c);
    x -= step;
    if (std::abs(step) <= 1e-15 * x) break;
  }
  const double a = x * x;
  return {true, a, dem::contact::jkr_force(E, R, gamma, a)};
}

Solved library_law(double c, double R, double gamma, double delta) {
  const dem::contact::JkrState s = dem::contact::jkr_state(c, R, gamma, delta);
  return {s.holds, s.a, s.force};
}

void solve_part(const std::map<std::string, std::string>& args) {
  const long n = static_cast<long>(number(args, "n", 200000));
  const int repeats = static_cast<int>(number(args, "repeats", 20));
  const double radius = number(args, "radius_mm", 6) / 1000;
  const double top = number(args, "overlap_pct", 5) / 100;
  const dem::Material soil{"soil", 1e7, 0.25, 1818};
  dem::Interaction in;
  in.normal = dem::NormalLaw::jkr;
  in.surface_energy_J_per_m2 = 5.0 * (radius / 0.004) * (radius / 0.004);
  const dem::PairCoefficients pc = dem::pair_coefficients(soil, soil, in);
  const double E = pc.E_eff, gamma = pc.gamma, c = dem::contact::jkr_overlap_coefficient(E, gamma);
  std::mt19937_64 rng(1);
  std::vector<double> r_eff(static_cast<std::size_t>(n)), delta(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double R = (i % 4 == 3) ? radius : 0.5 * radius;  // a quarter on walls
    const double dc = dem::contact::jkr_critical_overlap(E, R, gamma);
    r_eff[i] = R;
    delta[i] = std::uniform_real_distribution<double>(dc, top * R)(rng);
  }
  std::printf("# solve: %ld overlaps from delta_c to %.3g %% of R*, R %.4g mm, gamma %.4g J/m2, E* %.4g Pa\n",
              n, 100 * top, 1000 * radius, gamma, E);
  double max_da = 0, max_df = 0;
  long differ = 0;
  for (long i = 0; i < n; ++i) {
    const Solved x = newton_from_asymptote(E, r_eff[i], gamma, delta[i]);
    const Solved y = library_law(c, r_eff[i], gamma, delta[i]);
    if (x.holds != y.holds) {
      ++differ;
      continue;
    }
    if (!x.holds) continue;
    max_da = std::max(max_da, std::abs(y.a - x.a) / x.a);
    max_df =
        std::max(max_df, std::abs(y.force - x.force) / dem::contact::jkr_pull_off_force(r_eff[i], gamma));
  }
  std::printf(
      "largest difference: a %.3g (relative), F %.3g of the pull-off; %ld of %ld disagree on holding\n",
      max_da, max_df, differ, n);
  auto time = [&](auto&& law, const char* name) {
    double sum = 0;
    const double t0 = cpu_s();
    for (int r = 0; r < repeats; ++r)
      for (long i = 0; i < n; ++i) {
        const Solved s = law(r_eff[i], delta[i]);
        sum += s.force + s.a;
      }
    const double t = cpu_s() - t0;
    std::printf("%-28s %7.2f ns per contact (%.3f CPU s, checksum %.6g)\n", name,
                1e9 * t / (static_cast<double>(n) * repeats), t, sum);
    return t;
  };
  const double t_old = time([&](double R, double d) { return newton_from_asymptote(E, R, gamma, d); },
                            "newton from the asymptote");
  const double t_new =
      time([&](double R, double d) { return library_law(c, R, gamma, d); }, "library (jkr_state)");
  std::printf("speed-up of the law alone: %.2f x\n", t_old / t_new);
  // The best case of a warm start (the last step's u kept per contact, option (a) of issue 20's
  // cost work): the contact has not moved, so the stored u is the root and only the scale, t and
  // the Halley step remain. What it could save at most is the tabulated start.
  std::vector<double> u_last(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double inv_s = dem::contact::jkr_detail::inverse_cube_root(c * r_eff[i]);
    const double t = delta[i] * (inv_s / c);
    u_last[i] = t < dem::contact::jkr_detail::kCriticalT
                    ? 1.0
                    : dem::contact::jkr_detail::halley_u(dem::contact::jkr_detail::initial_u(t), t);
  }
  long k = 0;
  const double t_warm = time(
      [&](double R, double d) {
        const double v = c * R;
        const double inv_s = dem::contact::jkr_detail::inverse_cube_root(v);
        const double t = d * (inv_s / c);
        const double u0 = u_last[static_cast<std::size_t>(k)];
        k = k + 1 == n ? 0 : k + 1;
        if (t < dem::contact::jkr_detail::kCriticalT) return Solved{false, 0, 0};
        const double u = dem::contact::jkr_detail::halley_u(u0, t);
        const double x = v * inv_s * inv_s * u, u3 = u * u * u, scale = 2.0 * std::numbers::pi * gamma * R;
        return Solved{true, x * x, scale * (4.0 / 3.0) * u3 * u3 - 2.0 * scale * u3};
      },
      "warm start at the root");
  std::printf("a warm start's best case against the tabulated start: %.2f x\n", t_new / t_warm);
}

void heap_part(const std::map<std::string, std::string>& args) {
  const scenario::Fidelity f =
      scenario::fidelity_preset(args.count("fidelity") ? args.at("fidelity") : "check");
  const scenario::ContactParameters p;
  scenario::ReposeOptions o;
  o.threads = 1;
  o.seed = static_cast<std::uint64_t>(number(args, "seed", 1));
  const double t0 = cpu_s();
  const scenario::ReposeResult r = scenario::run_repose(f, p, o);
  const double t = cpu_s() - t0;
  const scenario::ReposeHeap& h = r.heaps.front();
  std::printf("# heap: %s, seed %lu, one thread\n", f.name.c_str(), static_cast<unsigned long>(o.seed));
  std::printf("heap %.2f deg, %ld particles, %.3g sphere-steps, %.2f CPU s, %.3g sphere-steps per CPU s\n",
              h.angle_deg, h.particles, static_cast<double>(r.sphere_steps), t,
              static_cast<double>(r.sphere_steps) / t);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto a = parse_args(argc, argv);
    draftlab::bench::require_known(a,
                                   {"fidelity", "n", "overlap_pct", "part", "radius_mm", "repeats", "seed"});
    const std::string parts = a.count("part") ? a.at("part") : "solve,heap";
    if (parts.find("solve") != std::string::npos) solve_part(a);
    if (parts.find("heap") != std::string::npos) heap_part(a);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jkr_solve: %s\n", e.what());
    return 2;
  }
}
