#include <cstdio>
#include <fstream>
#include <random>

#include "command.hpp"
#include "draftlab/core/json.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/plan/plan.hpp"

namespace draftlab::app {

namespace {

std::vector<double> levels(const QCommandLineParser& p, const QString& option, std::vector<double> fallback) {
  if (!p.isSet(option)) return fallback;
  std::vector<double> out;
  for (const auto& part : p.value(option).split(',', Qt::SkipEmptyParts)) {
    const auto v = csv::parse_finite(to_std(part.trimmed()));
    if (!v) throw InputError({"", std::nullopt, "--" + to_std(option)}, "'" + to_std(part) + "' is not a finite number");
    out.push_back(*v);
  }
  return out;
}

}  // namespace

int cmd_plan(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"out", "run sheet to write (CSV)", "FILE"});
  p.addOption({"seed", "random seed (default: drawn, and printed)", "N"});
  p.addOption({"rakes", "rake angles in degrees (default 30,45,60,75)", "LIST"});
  p.addOption({"depths", "depths in cm (default 15,25,40)", "LIST"});
  p.addOption({"speeds", "speeds in km/h (default 3,5)", "LIST"});
  p.addOption({"blocks", "number of blocks (default 4)", "N"});
  p.addOption({"width-cm", "tool width in cm (default 5)", "cm", "5"});
  p.addOption({"no-rolling", "leave out the opening dry run with the tine lifted"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Write a randomised run sheet of the factorial block design: every depth x speed x block of "
                     "one rake angle drawn in random order, one rake angle after another (thesis 4.2.2), opened "
                     "by a rolling-resistance run.",
                     status))
    return status;
  return guarded("plan", [&] {
    const std::string out = to_std(required_value(p, "out"));
    plan::Levels l;
    l.rakes_deg = levels(p, "rakes", l.rakes_deg);
    l.depths_cm = levels(p, "depths", l.depths_cm);
    l.speeds_kph = levels(p, "speeds", l.speeds_kph);
    if (p.isSet("blocks")) l.blocks = static_cast<int>(integer_value(p, "blocks", 1, 1000));
    l.width_cm = number_value(p, "width-cm", 0.1, 300.0);  // validate()'s (0, 300] cm
    l.rolling_first = !p.isSet("no-rolling");
    std::uint64_t seed = 0;
    if (p.isSet("seed")) {
      bool ok = false;
      seed = p.value("seed").toULongLong(&ok);
      if (!ok) throw InputError({"", std::nullopt, "--seed"}, "must be a whole number");
    } else {
      seed = std::random_device{}();
    }
    const auto rows = plan::make_plan(l, seed);
    write_file_replacing(out, plan::to_csv(rows), "--out");
    auto list = [](const std::vector<double>& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
      return s + "]";
    };
    write_meta(out, "plan",
               {{"design", json_string("factorial RCBD, runs randomised separately per rake angle (thesis 4.2.2)")},
                {"seed", std::to_string(seed)},
                {"rakes_deg", list(l.rakes_deg)},
                {"depths_cm", list(l.depths_cm)},
                {"speeds_kph", list(l.speeds_kph)},
                {"blocks", std::to_string(l.blocks)},
                {"width_cm", json_number(l.width_cm)},
                {"rolling_first", l.rolling_first ? "true" : "false"}});
    std::printf("%zu runs written to %s (seed %llu)\n", rows.size(), out.c_str(), static_cast<unsigned long long>(seed));
    return 0;
  });
}

}  // namespace draftlab::app
