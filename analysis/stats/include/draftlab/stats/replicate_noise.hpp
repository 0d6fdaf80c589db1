#pragma once
// How near any prediction can come to replicated measurements, and whether a prediction comes
// nearer than the replicates allow. The runs of one treatment (the thesis's blocks) scatter about
// their mean; a prediction constant within each treatment (one simulation per treatment, as the
// DEM and the thesis's EDEM column) splits its squared error exactly into that scatter and its
// distance from the treatment means:
//   sum (y - p)^2 = sum (y - ybar_t)^2 + sum_t n_t (ybar_t - p_t)^2,  so RMSE^2 = floor^2 + lack^2.
// With independent normal errors of one variance and p_t the true means,
// F = [sum_t n_t (ybar_t - p_t)^2 / T] / s^2 has the F(T, N - T) distribution (s^2 the pooled
// within-treatment variance): the classical lack-of-fit test, read in both tails. A small
// P(F >= f): the prediction misses the means by more than the scatter explains. A small
// P(F <= f): it sits nearer the measured means than even the true means would, as a prediction
// fitted to (or taken from) the same measurements does.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/treatment.hpp"

namespace draftlab::stats {

// The scatter of the runs about their own treatment means: what no prediction constant within a
// treatment can get under.
struct ReplicateFloor {
  std::size_t runs = 0;
  std::size_t treatments = 0;
  int df_within = 0;          // runs - treatments
  double within_sd = 0.0;     // pooled within-treatment sd, sqrt(SS_within / df_within)
  double floor_rmse = 0.0;    // RMSE of the runs about their own treatment means, sqrt(SS_within / runs)
};

struct ReplicateNoise {
  ReplicateFloor floor;
  double lack_rms = 0.0;   // sqrt(sum_t n_t (ybar_t - p_t)^2 / runs)
  double rmse = 0.0;       // of the prediction, = sqrt(floor_rmse^2 + lack_rms^2)
  double f = 0.0;          // lack-of-fit F on (treatments, df_within) df
  double p_farther = 0.0;  // P(F >= f)
  double p_closer = 0.0;   // P(F <= f)
};

// measured and treatment (any label naming a run's treatment) of equal length. Throws InputError
// (no location; the caller knows the file) for unequal lengths, a non-finite value, no treatment
// with two runs, or runs that do not scatter at all.
ReplicateFloor replicate_floor(const std::vector<double>& measured, const std::vector<std::string>& treatment);

// The same, with a prediction: throws InputError too for a prediction that differs within a
// treatment (by more than 1e-9 relative), where the split does not hold.
ReplicateNoise against_replicates(const std::vector<double>& measured, const std::vector<double>& predicted,
                                  const std::vector<std::string>& treatment);

// "replicate_floor_rmse=0.0960 lack_of_fit_rms=0.0262 lack_of_fit_F=0.2226 df=24,72 p_farther=1 p_closer=6.24e-05"
std::string replicate_noise_text(const ReplicateNoise& r);

// The treatment a run replicates: speed, rake, depth and width, not the block.
std::string replicate_key(const Treatment& t);

// What a report can say: the split when the prediction is one per treatment, else the floor alone,
// else nothing; `why` names what is missing (empty with the split).
struct ReplicateReport {
  std::optional<ReplicateFloor> floor;
  std::optional<ReplicateNoise> split;
  std::string why;
};
ReplicateReport replicate_report(const std::vector<double>& measured, const std::vector<double>& predicted,
                                 const std::vector<std::string>& treatment);
// replicate_noise_text of the split, "replicate_floor_rmse=0.0960" of the floor alone, or "".
std::string replicate_report_text(const ReplicateReport& r);

}  // namespace draftlab::stats
