#include <QJsonDocument>
#include <QJsonObject>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "command.hpp"
#include "progress.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/dem_bed/bench_bed.hpp"

namespace draftlab::app {
namespace {

std::filesystem::path default_cache() {
  if (const char* d = std::getenv("DRAFTLAB_CACHE")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return std::filesystem::path(x) / "draftlab";
  if (const char* h = std::getenv("HOME")) return std::filesystem::path(h) / ".cache" / "draftlab";
  return std::filesystem::temp_directory_path() / "draftlab-cache";
}

long positive_integer(const QCommandLineParser& p, const QString& option) {
  const double v = number_value(p, option);
  if (!(v >= 1) || v != std::floor(v))
    throw InputError({.field = "--" + to_std(option)}, "must be a positive whole number");
  return static_cast<long>(v);
}

}  // namespace

int cmd_bench(const QStringList& all_args) {
  // "bench bed ...": the benchmark's name comes first; the shared parser takes options only.
  QStringList args = all_args;
  const bool bed_named = args.size() >= 2 && args[1] == "bed";
  if (bed_named) args.removeAt(1);
  QCommandLineParser p;
  p.addOption({"spheres", "number of 4 mm spheres in the bed (4787 = the LIGGGHTS anchor)", "N", "4787"});
  p.addOption({"steps", "timed steps (after 500 untimed)", "S", "20000"});
  p.addOption({"threads", "OpenMP threads", "T", "1"});
  p.addOption({"json", "write the result as JSON to FILE", "FILE"});
  p.addOption({"cache", "folder of settled beds (default $DRAFTLAB_CACHE or ~/.cache/draftlab)", "DIR"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Usage: draftlab bench bed [OPTIONS]. Build and settle the DEM benchmark bed (cached), time S steps of it and report "
                     "particle-steps per second, as bench/dem/compare_liggghts.sh does for LIGGGHTS.",
                     status))
    return status;
  return guarded("bench", [&] {
    if (!bed_named) throw InputError({.field = "benchmark"}, "name the benchmark: 'draftlab bench bed ...' (the only one)");
    const long spheres = positive_integer(p, "spheres");
    const long steps = positive_integer(p, "steps");
    const int threads = static_cast<int>(positive_integer(p, "threads"));
    const std::filesystem::path cache = p.isSet("cache") ? std::filesystem::path(to_std(p.value("cache"))) : default_cache();
    const ProgressLine line(stderr);
    dem::System bed = dem_bed::settled_bed(static_cast<std::size_t>(spheres), threads, cache, [&](long done, long total) {
      char text[64];
      std::snprintf(text, sizeof text, "settling the bed: %3ld %%", 100 * done / total);
      line.show(text);
    });
    line.clear();
    const dem_bed::BenchResult r = dem_bed::time_bed(bed, steps, threads);
    QJsonObject o;
    o["spheres"] = static_cast<qint64>(r.spheres);
    o["steps"] = static_cast<qint64>(r.steps);
    o["threads"] = r.threads;
    o["seconds"] = r.seconds;
    o["particle_steps_per_s"] = r.particle_steps_per_s;
    o["contacts"] = static_cast<qint64>(r.contacts);
    const QByteArray json = QJsonDocument(o).toJson(QJsonDocument::Indented);
    if (p.isSet("json")) {
      write_file_replacing(to_std(p.value("json")), std::string_view(json.constData(), static_cast<std::size_t>(json.size())));
    }
    std::printf("%s", json.constData());
    return 0;
  });
}

}  // namespace draftlab::app
