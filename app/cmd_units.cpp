#include <cstdio>

#include "command.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::app {

int cmd_units(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"draft-kN", "draft in kN", "kN"});
  p.addOption({"width-cm", "tool width in cm (default 5, the thesis tine)", "cm", "5"});
  p.addOption({"speed-kph", "travel speed in km/h", "km/h"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Convert a draft and a speed to specific draft (kN/cm), N, m/s and drawbar power (kW).",
                     status))
    return status;
  return guarded("units", [&] {
    const double width_cm = number_value(p, "width-cm");
    if (p.isSet("draft-kN")) {
      const double draft_kN = number_value(p, "draft-kN");
      std::printf("draft_N=%.6g\nspecific_draft_kN_per_cm=%.6g\n", units::kN_to_N(draft_kN),
                  units::specific_draft_kN_per_cm(draft_kN, width_cm));
      if (p.isSet("speed-kph"))
        std::printf("drawbar_power_kW=%.6g\n", units::drawbar_power_kW(draft_kN, number_value(p, "speed-kph")));
    }
    if (p.isSet("speed-kph"))
      std::printf("speed_m_per_s=%.6g\n", units::kph_to_m_per_s(number_value(p, "speed-kph")));
    return 0;
  });
}

}  // namespace draftlab::app
