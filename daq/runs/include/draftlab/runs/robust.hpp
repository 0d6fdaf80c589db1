#pragma once
// Robust statistics of a reading stream. Pure functions over values.
#include <cstddef>
#include <utility>
#include <vector>

#include "draftlab/core/median.hpp"

namespace draftlab::runs {

// The median is core's (draftlab/core/median.hpp), included here for the runs' callers.
// Quantile by linear interpolation between order statistics (Hyndman & Fan type 7, R's default).
double quantile(std::vector<double> values, double p);
// Interquartile range, type-7 quartiles.
double interquartile_range(const std::vector<double>& values);
// Centred sliding median over `window` readings (odd, >= 1); the window shrinks at the ends.
std::vector<double> sliding_median(const std::vector<double>& values, int window);

// The start and stop transients of a run: the tine entering and leaving the soil. Readings
// before the smoothed signal first reaches `baseline + fraction x (level - baseline)` and after
// it last does are transient, where `level` is the whole-run median. Returns [first, last+1).
std::pair<std::size_t, std::size_t> steady_span(const std::vector<double>& values, double baseline,
                                                double fraction = 0.5, int smoothing_window = 5);

}  // namespace draftlab::runs
