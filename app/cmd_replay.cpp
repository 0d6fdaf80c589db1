#include <QDateTime>
#include <cstdio>

#include "cmd_log.hpp"
#include "command.hpp"
#include "progress.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/msi/format.hpp"
#include "draftlab/replay/replay.hpp"

namespace draftlab::app {

int cmd_replay(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"db", "the store (created if absent)", "DB"});
  p.addOption({"manifest", "replay manifest (CSV: file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc)",
               "FILE"});
  p.addOption({"rate", "max (default) or realtime: feed the bytes at their recorded arrival times", "RATE", "max"});
  p.addOption({"format", QString::fromStdString("line format of rows without a format column: " + msi::format_names_text()),
               "F", msi::kDefaultFormat});
  p.addOption({"nominal-hz", "line rate of captures without a NAME.times.csv sidecar (default 10)", "HZ", "10"});
  add_health_options(p);
  p.addOption({"allow-outside", "let the manifest name captures outside its own folder (symbolic links resolved)"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Replay recorded captures through the MSI parser into the store, one run per manifest row, "
                     "judged by the live logger's stream-health policy (same options, same defaults). "
                     "The manifest and every capture are checked before anything is stored; the same captures "
                     "replayed again store nothing.",
                     status))
    return status;
  return guarded("replay", [&] {
    const std::string db = to_std(required_value(p, "db"));
    const std::string rate = to_std(p.value("rate"));
    if (rate != "max" && rate != "realtime") throw InputError({"", std::nullopt, "--rate"}, "must be max or realtime");
    replay::Options o;
    o.rate = rate == "max" ? replay::Rate::max : replay::Rate::realtime;
    // An MSI display sends at most a few hundred lines a second.
    o.nominal_rate_hz = number_value(p, "nominal-hz", 0.001, 10000.0);
    o.health = health_from_options(p);
    o.ingested_at_s = static_cast<double>(QDateTime::currentMSecsSinceEpoch()) / 1000.0;
    if (const ProgressLine line(stderr); line.drawing())
      o.progress = [line](std::size_t done, std::size_t total) {
        line.show("replay: " + std::to_string(done) + "/" + std::to_string(total) + " captures");
        if (done == total) std::fputc('\n', stderr);
      };
    // Everything is checked before the store is opened: bad input leaves it untouched.
    const auto manifest = replay::read_manifest(to_std(required_value(p, "manifest")), to_std(p.value("format")),
                                                p.isSet("allow-outside"));
    auto store = store::Store::open(db);
    const auto result = replay::replay(manifest, store, o);
    if (result.already_stored) {
      std::printf("already replayed as session %lld: nothing stored\n", static_cast<long long>(result.session));
      return 0;
    }
    std::printf("session %lld\n", static_cast<long long>(result.session));
    std::printf("%-6s %-24s %8s %9s %9s %7s\n", "run", "file", "lines", "readings", "rejected", "frozen");
    for (const auto& r : result.runs)
      std::printf("%-6lld %-24s %8llu %9llu %9llu %7llu\n", static_cast<long long>(r.run), r.file.c_str(),
                  static_cast<unsigned long long>(r.lines), static_cast<unsigned long long>(r.readings),
                  static_cast<unsigned long long>(r.rejected), static_cast<unsigned long long>(r.frozen_events));
    return 0;
  });
}

}  // namespace draftlab::app
