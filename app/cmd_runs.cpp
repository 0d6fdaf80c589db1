#include "cmd_runs.hpp"

#include <QDateTime>
#include <cstdio>

#include "command.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"

namespace draftlab::app {

void add_summary_options(QCommandLineParser& p) {
  p.addOption({"rolling-kN", "rolling resistance to subtract from every run (default: the rolling run nearest in time)",
               "kN"});
  p.addOption({"filter-window", "sliding-median filter over N readings (odd) before the statistics", "N"});
  p.addOption({"trim-transients", "drop the start and stop transients before the statistics"});
}

runs::SummaryOptions summary_options(const QCommandLineParser& p) {
  runs::SummaryOptions o;
  if (p.isSet("rolling-kN")) o.rolling_kN = number_value(p, "rolling-kN");
  if (p.isSet("filter-window")) {
    const double w = number_value(p, "filter-window");
    if (w < 1 || w != static_cast<int>(w) || static_cast<int>(w) % 2 == 0)
      throw InputError({"", std::nullopt, "--filter-window"}, "must be an odd whole number of readings");
    o.filter_window = static_cast<int>(w);
  }
  o.trim_transients = p.isSet("trim-transients");
  return o;
}

std::string describe(const runs::SummaryOptions& o) {
  char buf[200];
  std::string rolling = o.rolling_kN ? "given " + std::to_string(*o.rolling_kN) + " kN" : "nearest rolling run in time";
  std::snprintf(buf, sizeof buf, "whole-run median; sliding-median filter %s; transients %s; rolling resistance: %s",
                o.filter_window > 1 ? std::to_string(o.filter_window).c_str() : "off",
                o.trim_transients ? "trimmed" : "kept", rolling.c_str());
  return buf;
}

namespace {

std::string opt(const std::optional<double>& v, const char* fmt = "%.4g") {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

int edit(const QCommandLineParser& p, store::Store& store) {
  bool ok = false;
  const long long run = p.value("edit").toLongLong(&ok);
  if (!ok) throw InputError({"", std::nullopt, "--edit"}, "must be a run number");
  const QString set = required_value(p, "set");
  const auto eq = set.indexOf('=');
  if (eq <= 0) throw InputError({"", std::nullopt, "--set"}, "must be FIELD=VALUE");
  const std::string reason = to_std(required_value(p, "reason"));
  const auto id = store.edit_run(run, to_std(set.left(eq)), to_std(set.mid(eq + 1)), reason,
                                 static_cast<double>(QDateTime::currentMSecsSinceEpoch()) / 1000.0);
  std::printf("edit %lld logged: run %lld %s\n", static_cast<long long>(id), run, qPrintable(set));
  return 0;
}

}  // namespace

int cmd_runs(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"db", "the store", "DB"});
  add_summary_options(p);
  p.addOption({"edit", "change one field of run N (logged with the old value and the reason)", "N"});
  p.addOption({"set", "with --edit: FIELD=VALUE (note, kind, block, speed_kph, rake_deg, depth_cm, width_cm, replicate)",
               "FIELD=VALUE"});
  p.addOption({"reason", "with --edit: why", "TEXT"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Per-run summary: readings used, lines rejected, median and interquartile range, the rolling "
                     "resistance subtracted, net draft and specific draft (kN/cm).",
                     status))
    return status;
  return guarded("runs", [&] {
    auto store = store::Store::open_existing(to_std(required_value(p, "db")));
    if (p.isSet("edit")) return edit(p, store);
    const auto options = summary_options(p);
    const auto summaries = runs::summarise(store, options);
    std::printf("# %s\n", describe(options).c_str());
    std::printf("%-4s %-7s %5s %5s %5s %5s %5s %-24s %6s %6s %8s %7s %8s %8s %8s %s\n", "run", "kind", "block", "speed",
                "rake", "depth", "width", "started_at_utc", "count", "reject", "median", "iqr", "rolling", "net_kN",
                "kN/cm", "note");
    for (const auto& s : summaries) {
      const auto& i = s.run.info;
      std::string rolling = opt(s.rolling_kN);
      if (s.rolling_run) rolling += "(r" + std::to_string(*s.rolling_run) + ")";
      std::printf("%-4lld %-7s %5s %5s %5s %5s %5g %-24s %6zu %6zu %8s %7s %8s %8s %8s %s\n",
                  static_cast<long long>(s.run.id), i.kind.c_str(), i.block ? std::to_string(*i.block).c_str() : "-",
                  opt(i.speed_kph).c_str(), opt(i.rake_deg).c_str(), opt(i.depth_cm).c_str(), i.width_cm,
                  format_utc(i.started_at_s).c_str(), s.count, s.rejected, opt(s.median_kN).c_str(),
                  opt(s.iqr_kN).c_str(), i.kind == "rolling" ? "" : rolling.c_str(), opt(s.net_draft_kN).c_str(),
                  opt(s.specific_draft_kN_per_cm).c_str(), s.problem.c_str());
    }
    return 0;
  });
}

}  // namespace draftlab::app
