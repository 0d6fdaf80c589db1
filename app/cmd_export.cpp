#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "cmd_runs.hpp"
#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/time.hpp"

namespace draftlab::app {

namespace {

using csv::number_field;

// One row per draft run: the measured dataset of DESIGN.md.
void write_dataset(std::ostream& out, const store::Store& store, const std::vector<runs::RunSummary>& summaries,
                   const runs::SummaryOptions& options) {
  std::vector<std::string> extras;  // union over runs, in first-seen order
  for (const auto& s : summaries)
    for (const auto& [name, value] : s.run.info.extras)
      if (std::find(extras.begin(), extras.end(), name) == extras.end()) extras.push_back(name);
  out << "# draftlab export: measured dataset\n# database: " << store.path() << "\n# " << describe(options) << "\n";
  out << "# specific draft = (median - rolling resistance) / width_cm\n";
  for (const auto& s : summaries) {
    out << "# run " << s.run.id << " " << s.run.info.kind << " " << s.run.info.source << ": readings "
        << s.count << ", lines rejected " << s.rejected << ", median " << number_field(s.median_kN) << " kN";
    if (s.run.info.kind == "run") {
      out << ", rolling " << number_field(s.rolling_kN) << " kN";
      if (s.rolling_run) out << " (run " << *s.rolling_run << ")";
    }
    out << "\n";
  }
  out << "block,speed_kph,rake_deg,depth_cm,width_cm,replicate,measured_kN_per_cm,started_at_utc";
  for (const auto& e : extras) out << "," << csv::escape(e);
  out << "\n";
  for (const auto& s : summaries) {
    if (s.run.info.kind != "run") continue;
    const auto& i = s.run.info;
    out << *i.block << "," << number_field(*i.speed_kph) << "," << number_field(*i.rake_deg) << ","
        << number_field(*i.depth_cm) << "," << number_field(i.width_cm) << "," << i.replicate << ","
        << number_field(*s.specific_draft_kN_per_cm) << "," << format_utc(i.started_at_s);
    for (const auto& e : extras) {
      std::string value;
      for (const auto& [name, v] : i.extras)
        if (name == e) value = v;
      out << "," << csv::escape(value);
    }
    out << "\n";
  }
}

void write_readings(std::ostream& out, const store::Store& store, const std::vector<runs::RunSummary>& summaries) {
  out << "# draftlab export: every stored reading\n# database: " << store.path() << "\n";
  for (const auto& s : summaries) {
    const auto& i = s.run.info;
    out << "# run " << s.run.id << " " << i.kind << " " << i.source;
    if (i.kind == "run")
      out << " block=" << *i.block << " speed_kph=" << number_field(*i.speed_kph)
          << " rake_deg=" << number_field(*i.rake_deg) << " depth_cm=" << number_field(*i.depth_cm)
          << " width_cm=" << number_field(i.width_cm);
    out << " started_at_utc=" << format_utc(i.started_at_s) << "\n";
  }
  out << "run,sequence,received_at_utc,kN,mode\n";
  for (const auto& s : summaries)
    for (const auto& r : store.readings(s.run.id))
      out << s.run.id << "," << r.sequence << "," << format_utc(r.received_at_s) << ","
          << number_field(r.kN) << "," << r.mode << "\n";
}

}  // namespace

int cmd_export(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"db", "the store", "DB"});
  p.addOption({"csv", "file to write", "FILE"});
  p.addOption({"readings", "write every reading of every run (run,sequence,received_at_utc,kN,mode) instead"});
  add_summary_options(p);
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Export the measured dataset (block,speed_kph,rake_deg,depth_cm,width_cm,replicate,"
                     "measured_kN_per_cm,started_at_utc and the extra columns carried from the manifest), one row "
                     "per run, for 'draftlab stats', 'predict' and 'loop'; or with --readings every reading.",
                     status))
    return status;
  return guarded("export", [&] {
    const std::string path = to_std(required_value(p, "csv"));
    const auto options = summary_options(p);
    auto store = store::Store::open_existing(to_std(required_value(p, "db")));
    const auto summaries = runs::summarise(store, options);
    if (!p.isSet("readings")) {
      std::string missing;
      for (const auto& s : summaries)
        if (s.run.info.kind == "run" && !s.specific_draft_kN_per_cm)
          missing += "\n  run " + std::to_string(s.run.id) + " (" + s.run.info.source + "): " + s.problem;
      if (!missing.empty()) throw std::runtime_error("no specific draft for" + missing);
    }
    std::ostringstream out;
    if (p.isSet("readings"))
      write_readings(out, store, summaries);
    else
      write_dataset(out, store, summaries, options);
    write_file_replacing(path, out.str(), "--csv");
    std::printf("wrote %s\n", path.c_str());
    return 0;
  });
}

}  // namespace draftlab::app
