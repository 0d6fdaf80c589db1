#include <cstdio>
#include <fstream>
#include <random>

#include "command.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/plan/plan.hpp"

namespace draftlab::app {

namespace {

std::vector<double> levels(const QCommandLineParser& p, const QString& option, std::vector<double> fallback) {
  if (!p.isSet(option)) return fallback;
  std::vector<double> out;
  for (const auto& part : p.value(option).split(',', Qt::SkipEmptyParts)) {
    bool ok = false;
    const double v = part.trimmed().toDouble(&ok);
    if (!ok) throw InputError({"", std::nullopt, "--" + to_std(option)}, "'" + to_std(part) + "' is not a number");
    out.push_back(v);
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
    if (p.isSet("blocks")) {
      const double b = number_value(p, "blocks");
      if (b != static_cast<int>(b)) throw InputError({"", std::nullopt, "--blocks"}, "must be a whole number");
      l.blocks = static_cast<int>(b);
    }
    l.width_cm = number_value(p, "width-cm");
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
    write_file_replacing(out, plan::to_csv(rows, seed), "--out");
    std::printf("%zu runs written to %s (seed %llu)\n", rows.size(), out.c_str(), static_cast<unsigned long long>(seed));
    return 0;
  });
}

}  // namespace draftlab::app
