#pragma once
// Synthetic experiments for the loop's tests: a design, a truth made of a model's prediction
// plus one effect the loop is not told of, noise and outliers, written as a measured dataset.
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::loop::testing {

// A small wedge-type model with the structure of McKyes-Ali (a weight term in d^2, a
// cohesion term in d, an adhesion term on the face in d cot(rake), a narrow-tine side
// factor), so that cohesion, friction angle and adhesion each leave their own trace. Not a
// published model: it stands in for analysis/models where a test wants a model it controls.
class WedgeTestModel final : public DraftModel {
 public:
  std::string name() const override { return "wedge-test"; }
  DraftPrediction predict(const Treatment& t, const Soil& s) const override {
    const double d_m = units::cm_to_m(t.working_depth_cm());
    const double a = units::deg_to_rad(t.rake_deg);
    const double tan_phi = std::tan(units::deg_to_rad(s.friction_angle_deg));
    const double n_gamma = (0.4 + 1.6 * tan_phi) * (1.2 - std::cos(a)) * 2.0;
    const double n_c = (1.0 + tan_phi) * (1.0 / std::sin(a) + 0.8);
    const double n_a = std::cos(a) / std::sin(a);
    const double side = 1.0 + 0.4 * t.working_depth_cm() / t.width_cm;
    const double v = units::kph_to_m_per_s(t.speed_kph);
    const double per_m_kN = ((s.bulk_density_kg_per_m3 * units::kStandardGravity_m_per_s2 / 1000.0) * d_m * d_m * n_gamma + s.cohesion_kPa * d_m * n_c) * side *
                                (1.0 + 0.05 * v * v) +
                            s.adhesion_kPa * d_m * n_a;
    DraftPrediction p;
    p.draft_kN = per_m_kN * units::cm_to_m(t.width_cm);
    return p;
  }
};

struct DesignRun {
  Treatment treatment;
  int run_order = 0;
  double attained_depth_cm = 0.0;
  double position_m = 0.0;
  std::string started_at_utc;  // written as a column when the first run has one
  double hours_into_session = 0.0;
};

struct Design {
  std::vector<int> blocks = {1, 2, 3, 4};
  std::vector<double> speeds_kph = {3, 5};
  std::vector<double> rakes_deg = {30, 45, 60, 75};
  std::vector<double> depths_cm = {10, 15, 20, 30, 40};
  unsigned seed = 1;
};

// A randomised complete block design: each block holds every treatment once, blocks run one
// after the other, the order within a block shuffled (Fisher-Yates on mt19937, fixed seed).
inline std::vector<DesignRun> make_design(const Design& d) {
  std::mt19937 rng(d.seed);
  std::vector<DesignRun> out;
  int order = 0;
  for (int b : d.blocks) {
    std::vector<DesignRun> block;
    for (double s : d.speeds_kph)
      for (double r : d.rakes_deg)
        for (double z : d.depths_cm) {
          DesignRun run;
          run.treatment.block = b;
          run.treatment.speed_kph = s;
          run.treatment.rake_deg = r;
          run.treatment.depth_cm = z;
          run.attained_depth_cm = z;
          run.position_m = 10.0 * b;
          block.push_back(run);
        }
    for (std::size_t i = block.size(); i > 1; --i) {
      const std::size_t j = std::uniform_int_distribution<std::size_t>(0, i - 1)(rng);
      std::swap(block[i - 1], block[j]);
    }
    for (auto& run : block) {
      run.run_order = ++order;
      out.push_back(run);
    }
  }
  return out;
}

// Each block on its own day (2026-03-0B), its runs every `minutes` from 08:00 UTC in run
// order: the instrument is zeroed at each day's first run.
inline void one_block_a_day(std::vector<DesignRun>& runs, double minutes = 6.0) {
  std::map<int, int> within;
  for (auto& r : runs) {
    const int k = within[r.treatment.block]++;
    const double h = k * minutes / 60.0;
    const int hh = 8 + static_cast<int>(h), mm = static_cast<int>(std::lround((h - std::floor(h)) * 60.0)) % 60;
    char t[40];
    std::snprintf(t, sizeof t, "2026-03-%02dT%02d:%02d:00Z", r.treatment.block, hh, mm);
    r.started_at_utc = t;
    r.hours_into_session = (hh - 8) + mm / 60.0;
  }
}

struct Noise {
  double sigma_kN_per_cm = 0.0;
  std::vector<std::size_t> outlier_runs;  // indices that get +outlier_sigmas sigma
  double outlier_sigmas = 8.0;
  unsigned seed = 7;
};

// CSV of a measured dataset: truth(run) plus Gaussian noise and outliers.
inline std::string measured_csv(const std::vector<DesignRun>& runs, const std::function<double(const DesignRun&)>& truth,
                                const Noise& noise, bool with_attained = true) {
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::string csv = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm,run_order,position_m";
  if (with_attained) csv += ",attained_depth_cm";
  const bool timed = !runs.empty() && !runs.front().started_at_utc.empty();
  if (timed) csv += ",started_at_utc";
  csv += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    double y = truth(r) + noise.sigma_kN_per_cm * gauss(rng);
    for (auto o : noise.outlier_runs)
      if (o == i) y += noise.outlier_sigmas * noise.sigma_kN_per_cm;
    char line[256];
    std::snprintf(line, sizeof line, "%d,%g,%g,%g,%.6f,%d,%g", r.treatment.block, r.treatment.speed_kph,
                  r.treatment.rake_deg, r.treatment.depth_cm, y, r.run_order, r.position_m);
    csv += line;
    if (with_attained) {
      std::snprintf(line, sizeof line, ",%g", r.attained_depth_cm);
      csv += line;
    }
    if (timed) csv += "," + r.started_at_utc;
    csv.push_back('\n');
  }
  return csv;
}

// Specific draft (kN/cm) of a model at a treatment, optionally at another working depth.
inline double specific(const DraftModel& m, Treatment t, const Soil& s, std::optional<double> depth_cm = {}) {
  t.attained_depth_cm = depth_cm;
  return m.predict(t, s).draft_kN / t.width_cm;
}

// Soil with its shear strength (c and tan phi) scaled by k.
inline Soil scaled(Soil s, double k) {
  s.cohesion_kPa *= k;
  s.friction_angle_deg = units::rad_to_deg(std::atan(k * std::tan(units::deg_to_rad(s.friction_angle_deg))));
  return s;
}

}  // namespace draftlab::loop::testing
