#include "draftlab/stats/replicate_noise.hpp"

#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <map>
#include <iomanip>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"

namespace draftlab::stats {

namespace {

struct Cell {
  std::size_t n = 0;
  double sum = 0.0;
  double mean() const { return sum / static_cast<double>(n); }
};

std::map<std::string, Cell> cells_of(const std::vector<double>& measured, const std::vector<std::string>& treatment) {
  if (measured.size() != treatment.size())
    throw InputError({}, "replicate noise: measured and treatment differ in length");
  std::map<std::string, Cell> cells;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (!std::isfinite(measured[i]))
      throw InputError({}, "replicate noise: run " + std::to_string(i + 1) + " has a non-finite measured value");
    Cell& c = cells[treatment[i]];
    ++c.n;
    c.sum += measured[i];
  }
  return cells;
}

ReplicateFloor floor_of(const std::vector<double>& measured, const std::vector<std::string>& treatment,
                        const std::map<std::string, Cell>& cells) {
  ReplicateFloor r;
  r.runs = measured.size();
  r.treatments = cells.size();
  r.df_within = static_cast<int>(r.runs) - static_cast<int>(r.treatments);
  if (r.df_within < 1)
    throw InputError({}, "replicate noise: no treatment has two runs, so there is no scatter to compare with");
  double ss_within = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double d = measured[i] - cells.at(treatment[i]).mean();
    ss_within += d * d;
  }
  if (!(ss_within > 0.0))
    throw InputError({}, "replicate noise: the runs of every treatment are equal, there is no scatter");
  r.within_sd = std::sqrt(ss_within / r.df_within);
  r.floor_rmse = std::sqrt(ss_within / static_cast<double>(r.runs));
  return r;
}

// Each treatment's one prediction; refuses a prediction that differs within a treatment.
std::map<std::string, double> prediction_per_treatment(const std::vector<double>& predicted,
                                                       const std::vector<std::string>& treatment) {
  if (predicted.size() != treatment.size())
    throw InputError({}, "replicate noise: predicted and treatment differ in length");
  std::map<std::string, double> one;
  std::map<std::string, std::size_t> first_run;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (!std::isfinite(predicted[i]))
      throw InputError({}, "replicate noise: run " + std::to_string(i + 1) + " has a non-finite prediction");
    const auto [it, fresh] = one.try_emplace(treatment[i], predicted[i]);
    if (fresh) {
      first_run[treatment[i]] = i;
    } else if (std::abs(predicted[i] - it->second) > 1e-9 * std::max(1.0, std::abs(it->second))) {
      throw InputError({}, "replicate noise: the prediction differs within treatment " + treatment[i] + " (runs " +
                               std::to_string(first_run[treatment[i]] + 1) + " and " + std::to_string(i + 1) +
                               "); the split needs one prediction per treatment");
    }
  }
  return one;
}

}  // namespace

ReplicateFloor replicate_floor(const std::vector<double>& measured, const std::vector<std::string>& treatment) {
  return floor_of(measured, treatment, cells_of(measured, treatment));
}

ReplicateNoise against_replicates(const std::vector<double>& measured, const std::vector<double>& predicted,
                                  const std::vector<std::string>& treatment) {
  const std::map<std::string, Cell> cells = cells_of(measured, treatment);
  const std::map<std::string, double> prediction = prediction_per_treatment(predicted, treatment);
  ReplicateNoise r;
  r.floor = floor_of(measured, treatment, cells);
  double ss_lack = 0.0;
  for (const auto& [key, c] : cells) {
    const double d = c.mean() - prediction.at(key);
    ss_lack += static_cast<double>(c.n) * d * d;
  }
  r.lack_rms = std::sqrt(ss_lack / static_cast<double>(r.floor.runs));
  r.rmse = std::hypot(r.floor.floor_rmse, r.lack_rms);
  r.f = (ss_lack / static_cast<double>(r.floor.treatments)) / (r.floor.within_sd * r.floor.within_sd);
  const boost::math::fisher_f_distribution<double> dist(static_cast<double>(r.floor.treatments), r.floor.df_within);
  r.p_closer = boost::math::cdf(dist, r.f);
  r.p_farther = boost::math::cdf(boost::math::complement(dist, r.f));
  return r;
}

std::string replicate_noise_text(const ReplicateNoise& r) {
  std::ostringstream o;
  o.precision(4);
  o << std::fixed << "replicate_floor_rmse=" << r.floor.floor_rmse << " lack_of_fit_rms=" << r.lack_rms;
  o << std::defaultfloat << std::setprecision(4) << " lack_of_fit_F=" << r.f << " df=" << r.floor.treatments << ","
    << r.floor.df_within << std::setprecision(3) << " p_farther=" << r.p_farther << " p_closer=" << r.p_closer;
  return o.str();
}

std::string replicate_key(const Treatment& t) {
  return csv::number_field(t.speed_kph) + "|" + csv::number_field(t.rake_deg) + "|" + csv::number_field(t.depth_cm) +
         "|" + csv::number_field(t.width_cm);
}

ReplicateReport replicate_report(const std::vector<double>& measured, const std::vector<double>& predicted,
                                 const std::vector<std::string>& treatment) {
  ReplicateReport r;
  try {
    r.split = against_replicates(measured, predicted, treatment);
    r.floor = r.split->floor;
    return r;
  } catch (const InputError& e) {
    r.why = e.what();
  }
  try {
    r.floor = replicate_floor(measured, treatment);
  } catch (const InputError& e) {
    r.why = e.what();
  }
  return r;
}

std::string replicate_report_text(const ReplicateReport& r) {
  if (r.split) return replicate_noise_text(*r.split);
  if (!r.floor) return "";
  std::ostringstream o;
  o.precision(4);
  o << std::fixed << "replicate_floor_rmse=" << r.floor->floor_rmse;
  return o.str();
}

}  // namespace draftlab::stats
