#include <cstdio>
#include <fstream>

#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/stats/measured.hpp"

namespace draftlab::app {

int cmd_stats(const QStringList& args) {
  QCommandLineParser p;
  p.addOption(
      {"csv", "measured dataset (block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm[,predicted_kN_per_cm])",
       "FILE"});
  p.addOption({"json", "also write the results as JSON to FILE", "FILE"});
  p.addOption({"include-excluded", "use rows whose excluded column is set (export --include-excluded) too"});
  p.addOption(
      {"terms",
       "model terms, e.g. \"block,speed,rake,depth,rake:depth\" (a*b expands to a,b,a:b); default: main "
       "effects and all two-way interactions of block, speed, rake, depth",
       "LIST"});
  int status = 0;
  if (!parse_or_exit(
          p, args,
          "K-S normality per block, Type III factorial ANOVA, and (with predicted_kN_per_cm) paired "
          "t-test and regression of measured on predicted, printed as SPSS-like tables.",
          status))
    return status;
  return guarded("stats", [&] {
    auto table = csv::read_file(to_std(required_value(p, "csv")));
    // A dataset exported with --include-excluded marks the excluded runs; they stay out unless asked.
    if (const auto excluded = table.column("excluded"); excluded && !p.isSet("include-excluded")) {
      std::size_t kept = 0;
      for (std::size_t r = 0; r < table.rows.size(); ++r) {
        if (*excluded < table.rows[r].size() && !table.rows[r][*excluded].empty()) continue;
        table.rows[kept] = table.rows[r];
        table.row_lines[kept] = table.row_lines[r];
        ++kept;
      }
      if (kept < table.rows.size())
        std::fprintf(stderr, "draftlab stats: %zu excluded rows left out (--include-excluded uses them)\n",
                     table.rows.size() - kept);
      table.rows.resize(kept);
      table.row_lines.resize(kept);
    }
    const auto data = stats::read_measured_dataset(table);
    std::vector<stats::Term> terms;
    if (p.isSet("terms")) terms = stats::parse_terms(to_std(p.value("terms")), data);
    const auto analysis = stats::analyse_measured(data, terms);
    if (p.isSet("json")) {
      const std::string path = to_std(p.value("json"));
      write_file_replacing(path, stats::to_json(analysis), "--json");
    }
    std::fputs(stats::to_text(analysis).c_str(), stdout);
    return 0;
  });
}

}  // namespace draftlab::app
