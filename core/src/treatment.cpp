#include "draftlab/core/treatment.hpp"

#include <cmath>
#include <cstdio>

#include "draftlab/core/error.hpp"

namespace draftlab {

bool Treatment::same_levels(const Treatment& other) const {
  return block == other.block && speed_kph == other.speed_kph && rake_deg == other.rake_deg &&
         depth_cm == other.depth_cm && width_cm == other.width_cm;
}

void validate(const Treatment& t, const std::string& file, std::optional<long> line) {
  auto fail = [&](const char* field, const std::string& why) {
    throw InputError({file, line, field}, why);
  };
  if (t.block < 0) fail("block", "must be 0 (none) or a positive block number");
  if (!std::isfinite(t.speed_kph) || t.speed_kph < 0.0 || t.speed_kph > 40.0)
    fail("speed_kph", "must be between 0 and 40 km/h");
  if (!std::isfinite(t.rake_deg) || t.rake_deg <= 0.0 || t.rake_deg > 90.0)
    fail("rake_deg", "must be in (0, 90] degrees from the horizontal");
  if (!std::isfinite(t.depth_cm) || t.depth_cm <= 0.0 || t.depth_cm > 100.0)
    fail("depth_cm", "must be in (0, 100] cm");
  if (!std::isfinite(t.width_cm) || t.width_cm <= 0.0 || t.width_cm > 300.0)
    fail("width_cm", "must be in (0, 300] cm");
  if (t.attained_depth_cm && (!std::isfinite(*t.attained_depth_cm) || *t.attained_depth_cm <= 0.0))
    fail("attained_depth_cm", "must be a positive depth in cm");
}

std::string describe(const Treatment& t) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "block=%d speed=%g km/h rake=%g deg depth=%g cm width=%g cm", t.block,
                t.speed_kph, t.rake_deg, t.depth_cm, t.width_cm);
  return buf;
}

std::string treatment_key(const Treatment& t, bool ignore_block) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d|%.6g|%.6g|%.6g|%.6g", ignore_block ? 0 : t.block, t.speed_kph, t.rake_deg,
                t.depth_cm, t.width_cm);
  return buf;
}

}  // namespace draftlab
