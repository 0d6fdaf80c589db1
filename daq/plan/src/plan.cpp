#include "draftlab/plan/plan.hpp"

#include <cstdio>
#include <sstream>

#include "draftlab/core/error.hpp"

namespace draftlab::plan {

Draw::Draw(std::uint64_t seed) : engine_(seed) {}

std::uint64_t Draw::below(std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do x = engine_();
  while (x >= limit);
  return x % n;
}

std::vector<Row> make_plan(const Levels& levels, std::uint64_t seed) {
  if (levels.rakes_deg.empty()) throw InputError({"", std::nullopt, "--rakes"}, "no rake angle given");
  if (levels.depths_cm.empty()) throw InputError({"", std::nullopt, "--depths"}, "no depth given");
  if (levels.speeds_kph.empty()) throw InputError({"", std::nullopt, "--speeds"}, "no speed given");
  if (levels.blocks < 1) throw InputError({"", std::nullopt, "--blocks"}, "needs at least one block");
  for (double r : levels.rakes_deg)
    if (!(r > 0 && r <= 90)) throw InputError({"", std::nullopt, "--rakes"}, "rake angles lie in (0, 90] degrees");
  for (double d : levels.depths_cm)
    if (!(d > 0 && d <= 100)) throw InputError({"", std::nullopt, "--depths"}, "depths lie in (0, 100] cm");
  for (double v : levels.speeds_kph)
    if (!(v > 0 && v <= 40)) throw InputError({"", std::nullopt, "--speeds"}, "speeds lie in (0, 40] km/h");
  if (!(levels.width_cm > 0)) throw InputError({"", std::nullopt, "--width-cm"}, "the width must be positive");

  Draw draw(seed);
  std::vector<Row> rows;
  if (levels.rolling_first) rows.push_back({0, "rolling", 0, 0, 0, 0, levels.width_cm});
  for (double rake : levels.rakes_deg) {
    std::vector<Row> basket;  // the slips of paper for this rake angle
    for (int block = 1; block <= levels.blocks; ++block)
      for (double depth : levels.depths_cm)
        for (double speed : levels.speeds_kph) basket.push_back({0, "run", block, speed, rake, depth, levels.width_cm});
    // Drawn one by one without replacement (Fisher-Yates from the front).
    for (std::size_t i = 0; i < basket.size(); ++i) {
      const std::size_t j = i + static_cast<std::size_t>(draw.below(basket.size() - i));
      std::swap(basket[i], basket[j]);
    }
    rows.insert(rows.end(), basket.begin(), basket.end());
  }
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].run_order = static_cast<int>(i + 1);
  return rows;
}

std::string to_csv(const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm\n";
  for (const auto& r : rows) {
    char buf[200];
    if (r.kind == "rolling")
      std::snprintf(buf, sizeof buf, "%d,rolling,,,,,%g\n", r.run_order, r.width_cm);
    else
      std::snprintf(buf, sizeof buf, "%d,run,%d,%g,%g,%g,%g\n", r.run_order, r.block, r.speed_kph, r.rake_deg,
                    r.depth_cm, r.width_cm);
    out << buf;
  }
  return out.str();
}

}  // namespace draftlab::plan
