#pragma once
#include <compare>
#include <optional>
#include <string>

namespace draftlab {

// One cell of the tillage experiment: where (block), how fast, which tine, how deep.
// The thesis's tine is 5 cm wide (thesis 4.2.1); replicate distinguishes repeated runs.
struct Treatment {
  int block = 0;  // 0: no block (a prediction, or a design without blocks)
  double speed_kph = 0.0;
  double rake_deg = 0.0;
  double depth_cm = 0.0;
  double width_cm = 5.0;
  int replicate = 1;
  std::optional<double> attained_depth_cm;  // what the tine really reached, when measured
  std::optional<double> run_time_s;         // seconds since the epoch (UTC) when the run started

  // The depth the tool worked at: attained when known, nominal otherwise.
  double working_depth_cm() const { return attained_depth_cm.value_or(depth_cm); }

  // Same factor levels (block, speed, rake, depth, width); replicate and measurements ignored.
  bool same_levels(const Treatment& other) const;
};

// Throws InputError (field named) when a value is outside what a tine can physically do.
void validate(const Treatment& t, const std::string& file = "", std::optional<long> line = std::nullopt);

// "block=1 speed=3 km/h rake=30 deg depth=15 cm"
std::string describe(const Treatment& t);

// A key that identifies the factor levels, for joining measured with predicted rows
// and for caches. Blocks are left out when ignore_block is set (predictions per treatment).
std::string treatment_key(const Treatment& t, bool ignore_block = false);

}  // namespace draftlab
