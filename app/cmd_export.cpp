#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "cmd_runs.hpp"
#include "command.hpp"
#include "draftlab/core/json.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/time.hpp"

namespace draftlab::app {

namespace {

using csv::number_field;

// Runs of kind "run" with no place in the measured dataset, and why.
struct LeftOut {
  store::Id run = 0;
  std::string why;
};

bool has_treatment(const store::RunInfo& i) { return i.block && i.speed_kph && i.rake_deg && i.depth_cm; }

bool left_out(const std::vector<LeftOut>& l, store::Id run) {
  return std::any_of(l.begin(), l.end(), [&](const LeftOut& x) { return x.run == run; });
}


// One row per draft run: the measured dataset of DESIGN.md. Line 1 is the header.
void write_dataset(std::ostream& out, const std::vector<runs::RunSummary>& summaries, const std::vector<LeftOut>& left,
                   bool include_excluded) {
  std::vector<std::string> extras;  // union over runs, in first-seen order
  for (const auto& s : summaries)
    for (const auto& [name, value] : s.run.info.extras)
      if (std::find(extras.begin(), extras.end(), name) == extras.end()) extras.push_back(name);
  out << "block,speed_kph,rake_deg,depth_cm,width_cm,replicate,measured_kN_per_cm,started_at_utc";
  for (const auto& e : extras) out << "," << csv::escape(e);
  // Excluded runs appear only when asked for, and then say so: `stats` leaves them out again.
  if (include_excluded) out << ",excluded";
  out << ",note\n";
  for (const auto& s : summaries) {
    if (s.run.info.kind != "run" || left_out(left, s.run.id)) continue;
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
    if (include_excluded) out << "," << csv::escape(s.run.excluded ? s.run.excluded_reason : "");
    std::string notes;
    for (const auto& note : s.notes) notes += (notes.empty() ? "" : "; ") + note;
    out << "," << csv::escape(notes) << "\n";
  }
}

void write_readings(std::ostream& out, const store::Store& store, const std::vector<runs::RunSummary>& summaries) {
  out << "run,sequence,received_at_utc,kN,mode\n";
  for (const auto& s : summaries)
    for (const auto& r : store.readings(s.run.id))
      out << s.run.id << "," << r.sequence << "," << format_utc(r.received_at_s) << ","
          << number_field(r.kN) << "," << r.mode << "\n";
}

std::string json_opt(const std::optional<double>& v) { return v ? json_number(*v) : "null"; }

// Each run as the export saw it: what was stored, what the summary made of it, why a run has no row.
std::string runs_json(const std::vector<runs::RunSummary>& summaries, const std::vector<LeftOut>& left) {
  std::string out = "[";
  for (std::size_t k = 0; k < summaries.size(); ++k) {
    const auto& s = summaries[k];
    const auto& i = s.run.info;
    JsonFields f = {{"run", std::to_string(s.run.id)},
                    {"kind", json_string(i.kind)},
                    {"source", json_string(i.source)},
                    {"block", i.block ? std::to_string(*i.block) : "null"},
                    {"speed_kph", json_opt(i.speed_kph)},
                    {"rake_deg", json_opt(i.rake_deg)},
                    {"depth_cm", json_opt(i.depth_cm)},
                    {"width_cm", json_number(i.width_cm)},
                    {"started_at_utc", json_string(format_utc(i.started_at_s))},
                    {"readings", std::to_string(s.count)},
                    {"lines_rejected", std::to_string(s.rejected)},
                    {"median_kN", json_opt(s.median_kN)}};
    if (i.kind == "run") {
      f.emplace_back("rolling_kN", json_opt(s.rolling_kN));
      f.emplace_back("rolling_run", s.rolling_run ? std::to_string(*s.rolling_run) : "null");
    }
    for (const auto& l : left)
      if (l.run == s.run.id) f.emplace_back("left_out", json_string(l.why));
    out += (k ? ",\n    " : "\n    ") + json_object(f, 6);
  }
  return out + "\n  ]";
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
    const auto store = store::Store::open_read_only(to_std(required_value(p, "db")));
    const auto summaries = runs::summarise(store, options);
    // A run without readings (stopped at once) or without a treatment has no row to give: it is
    // left out, said on stderr, rather than blocking the rest. A run whose draft is missing for
    // another reason (no rolling resistance) is the user's to settle, so the export refuses.
    std::vector<LeftOut> left;
    if (!p.isSet("readings")) {
      std::string missing;
      for (const auto& s : summaries) {
        if (s.run.info.kind != "run") continue;
        if (!has_treatment(s.run.info))
          left.push_back({s.run.id, "no treatment (block, speed_kph, rake_deg, depth_cm): set it with 'draftlab runs "
                                    "--edit " + std::to_string(s.run.id) + " --set FIELD=VALUE'"});
        else if (!s.median_kN)
          left.push_back({s.run.id, "no readings"});
        else if (!s.specific_draft_kN_per_cm)
          missing += "\n  run " + std::to_string(s.run.id) + " (" + s.run.info.source + "): " + s.problem;
      }
      if (!missing.empty()) throw std::runtime_error("no specific draft for" + missing);
    }
    std::ostringstream out;
    if (p.isSet("readings"))
      write_readings(out, store, summaries);
    else
      write_dataset(out, summaries, left, options.include_excluded);
    write_file_replacing(path, out.str(), "--csv");
    JsonFields meta = {{"content", json_string(p.isSet("readings") ? "every stored reading" : "measured dataset")},
                       {"database", json_string(store.path())}};
    if (!p.isSet("readings")) {
      meta.emplace_back("summary", json_string(describe(options)));
      meta.emplace_back("specific_draft", json_string("(median - rolling resistance) / width_cm"));
    }
    meta.emplace_back("runs", runs_json(summaries, left));
    write_meta(path, "export", meta);
    for (const auto& l : left)
      std::fprintf(stderr, "draftlab export: run %lld left out of the dataset: %s\n", static_cast<long long>(l.run),
                   l.why.c_str());
    std::printf("wrote %s (provenance in %s.meta.json)\n", path.c_str(), path.c_str());
    return 0;
  });
}

}  // namespace draftlab::app
