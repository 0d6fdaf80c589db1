#include "cmd_runs.hpp"

#include <QDateTime>
#include <algorithm>
#include <cstdio>

#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::app {

void add_summary_options(QCommandLineParser& p) {
  p.addOption({"rolling-kN", "rolling resistance to subtract from every run (default: the rolling run nearest in time)",
               "kN"});
  p.addOption({"filter-window", "sliding-median filter over N readings (odd) before the statistics", "N"});
  p.addOption({"trim-transients", "drop the start and stop transients before the statistics"});
  p.addOption({"include-excluded", "use excluded runs (redone, skipped, or excluded by an edit) too"});
  p.addOption({"drop-frozen", "leave out the stale repeats of each flagged frozen stretch (default: kept, flagged)"});
}

runs::SummaryOptions summary_options(const QCommandLineParser& p) {
  runs::SummaryOptions o;
  // A rolling resistance above the tractor's whole pull (~1000 kN) is a typo, not a tare.
  if (p.isSet("rolling-kN")) o.rolling_kN = number_value(p, "rolling-kN", 0.0, 1000.0);
  if (p.isSet("filter-window")) {
    const long w = integer_value(p, "filter-window", 1, 100001);
    if (w % 2 == 0) throw InputError({"", std::nullopt, "--filter-window"}, "must be an odd whole number of readings");
    o.filter_window = static_cast<int>(w);
  }
  o.trim_transients = p.isSet("trim-transients");
  o.include_excluded = p.isSet("include-excluded");
  o.drop_frozen = p.isSet("drop-frozen");
  return o;
}

std::string describe(const runs::SummaryOptions& o) {
  char buf[200];
  std::string rolling = o.rolling_kN ? "given " + std::to_string(*o.rolling_kN) + " kN" : "nearest rolling run in time";
  std::snprintf(buf, sizeof buf,
                "whole-run median; sliding-median filter %s; transients %s; frozen repeats %s; rolling resistance: %s; "
                "excluded runs %s",
                o.filter_window > 1 ? std::to_string(o.filter_window).c_str() : "off",
                o.trim_transients ? "trimmed" : "kept", o.drop_frozen ? "dropped" : "kept", rolling.c_str(),
                o.include_excluded ? "used" : "left out");
  return buf;
}

namespace {

std::string opt(const std::optional<double>& v, const char* fmt = "%.4g") {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

// An edited value passes the checks the manifest's would: a whole block and replicate, finite
// numbers inside the physical ranges of validate(). Fields this does not know go on to the store.
void check_edit(const std::string& field, const std::string& value) {
  const InputLocation where{"", std::nullopt, field};
  if (field == "kind") {
    if (value != "run" && value != "rolling") throw InputError(where, "'" + value + "' is neither run nor rolling");
    return;
  }
  if (field == "block" || field == "replicate") {
    const auto v = csv::parse_integer(value);
    if (!v) throw InputError(where, "'" + value + "' is not a whole number");
    if (field == "replicate" && *v < 1) throw InputError(where, "must be 1 or more");
    Treatment t{.speed_kph = 3, .rake_deg = 45, .depth_cm = 15};  // valid levels; only the block is checked
    t.block = field == "block" ? static_cast<int>(std::clamp(*v, -1L, 1000000L)) : 0;
    validate(t);
    return;
  }
  if (field == "speed_kph" || field == "rake_deg" || field == "depth_cm" || field == "width_cm") {
    const auto v = csv::parse_finite(value);
    if (!v) throw InputError(where, "'" + value + "' is not a finite number");
    Treatment t{.speed_kph = 3, .rake_deg = 45, .depth_cm = 15};  // valid levels; the edited one replaces its own
    if (field == "speed_kph") t.speed_kph = *v;
    if (field == "rake_deg") t.rake_deg = *v;
    if (field == "depth_cm") t.depth_cm = *v;
    if (field == "width_cm") t.width_cm = *v;
    validate(t);
  }
}

int edit(const QCommandLineParser& p, store::Store& store) {
  const long long run = integer_value(p, "edit", 1, std::numeric_limits<long>::max());
  const QString set = required_value(p, "set");
  const auto eq = set.indexOf('=');
  if (eq <= 0) throw InputError({"", std::nullopt, "--set"}, "must be FIELD=VALUE");
  const std::string reason = to_std(required_value(p, "reason"));
  check_edit(to_std(set.left(eq)), to_std(set.mid(eq + 1)));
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
  p.addOption({"set",
               "with --edit: FIELD=VALUE (note, kind, block, speed_kph, rake_deg, depth_cm, width_cm, replicate; "
               "excluded=yes|no, the reason becomes the exclusion's)",
               "FIELD=VALUE"});
  p.addOption({"reason", "with --edit: why", "TEXT"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Per-run summary: readings used, lines rejected, median and interquartile range, the rolling "
                     "resistance subtracted, net draft and specific draft (kN/cm).",
                     status))
    return status;
  return guarded("runs", [&] {
    const auto options = summary_options(p);  // options first: a typo costs nothing
    const std::string db = to_std(required_value(p, "db"));
    // Only an edit writes; a listing reads, beside a logger or from a read-only copy.
    if (p.isSet("edit")) {
      auto writable = store::Store::open_existing(db);
      return edit(p, writable);
    }
    const auto store = store::Store::open_read_only(db);
    const auto summaries = runs::summarise(store, options);
    std::printf("# %s\n", describe(options).c_str());
    std::printf("%-4s %-7s %5s %5s %5s %5s %5s %-24s %6s %6s %8s %7s %8s %8s %8s %s\n", "run", "kind", "block", "speed",
                "rake", "depth", "width", "started_at_utc", "count", "reject", "median", "iqr", "rolling", "net_kN",
                "kN/cm", "remarks");
    for (const auto& s : summaries) {
      const auto& i = s.run.info;
      std::string rolling = opt(s.rolling_kN);
      if (s.rolling_run) rolling += "(r" + std::to_string(*s.rolling_run) + ")";
      // The last column: why a figure is missing, the exclusion, then the notes.
      std::string remarks = s.problem;
      auto add = [&](const std::string& text) { remarks += (remarks.empty() ? "" : "; ") + text; };
      if (s.run.excluded) add("EXCLUDED: " + s.run.excluded_reason);
      for (const auto& note : s.notes) add("note: " + note);
      std::printf("%-4lld %-7s %5s %5s %5s %5s %5g %-24s %6zu %6zu %8s %7s %8s %8s %8s %s\n",
                  static_cast<long long>(s.run.id), i.kind.c_str(), i.block ? std::to_string(*i.block).c_str() : "-",
                  opt(i.speed_kph).c_str(), opt(i.rake_deg).c_str(), opt(i.depth_cm).c_str(), i.width_cm,
                  format_utc(i.started_at_s).c_str(), s.count, s.rejected, opt(s.median_kN).c_str(),
                  opt(s.iqr_kN).c_str(), i.kind == "rolling" ? "" : rolling.c_str(), opt(s.net_draft_kN).c_str(),
                  opt(s.specific_draft_kN_per_cm).c_str(), remarks.c_str());
    }
    if (!options.include_excluded) {
      bool first = true;
      for (const auto& r : store.runs()) {
        if (!r.excluded) continue;
        if (first) std::printf("# excluded runs, left out above (--include-excluded uses them):\n");
        first = false;
        std::printf("#   run %lld%s: %s\n", static_cast<long long>(r.id),
                    r.info.kind == "rolling" ? " (rolling)" : "", r.excluded_reason.c_str());
      }
    }
    return 0;
  });
}

}  // namespace draftlab::app
