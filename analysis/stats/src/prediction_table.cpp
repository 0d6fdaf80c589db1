#include "draftlab/stats/prediction_table.hpp"

#include <filesystem>

#include <cstdio>
#include <map>

#include "draftlab/core/error.hpp"

namespace draftlab::stats {

std::string describe_levels(const Treatment& t) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "speed %g km/h, rake %g deg, depth %g cm", t.speed_kph, t.rake_deg, t.depth_cm);
  std::string s = buf;
  if (t.width_cm != 5.0) {
    std::snprintf(buf, sizeof buf, ", width %g cm", t.width_cm);
    s += buf;
  }
  if (t.block != 0) s = "block " + std::to_string(t.block) + ", " + s;
  return s;
}

PredictionTable::PredictionTable(std::string file, std::vector<Prediction> rows) : file_(std::move(file)) {
  std::map<std::string, const Prediction*> by_key;
  std::map<std::string, std::pair<bool, bool>> blocks_seen;  // treatment -> (block-free, per-block)
  std::map<std::string, long> first_line;
  for (const auto& p : rows) {
    const std::string key = treatment_key(p.treatment);
    if (auto it = by_key.find(key); it != by_key.end()) {
      if (it->second->predicted_kN_per_cm != p.predicted_kN_per_cm)
        throw InputError({file_, p.line, "predicted_kN_per_cm"},
                         describe_levels(p.treatment) +
                             " is predicted twice with different values (also line " +
                             std::to_string(it->second->line) + ")");
      continue;  // an identical repeat (a prediction per replicate) adds nothing
    }
    by_key[key] = &p;
    const std::string levels = treatment_key(p.treatment, true);
    auto& seen = blocks_seen[levels];
    (p.treatment.block == 0 ? seen.first : seen.second) = true;
    if (seen.first && seen.second)
      throw InputError({file_, p.line, "block"},
                       describe_levels(p.treatment) +
                           " has predictions both for a block and for no block (line " +
                           std::to_string(first_line[levels]) + "); which applies is ambiguous");
    first_line.emplace(levels, p.line);
    rows_.push_back(p);
  }
  if (rows_.empty()) throw InputError({file_, std::nullopt, ""}, "no predictions in the file");
}

const Prediction* PredictionTable::find(const Treatment& t) const {
  const Prediction* block_free = nullptr;
  for (const auto& p : rows_) {
    if (!(p.treatment.speed_kph == t.speed_kph && p.treatment.rake_deg == t.rake_deg &&
          p.treatment.depth_cm == t.depth_cm && p.treatment.width_cm == t.width_cm))
      continue;
    if (p.treatment.block == t.block) return &p;
    if (p.treatment.block == 0) block_free = &p;
  }
  return block_free;
}

PredictionTable prediction_table(const csv::Table& table) {
  const auto treatments = csv::read_treatments(table);
  const auto predicted = table.require_column("predicted_kN_per_cm");
  std::vector<Prediction> rows;
  rows.reserve(treatments.size());
  for (std::size_t r = 0; r < treatments.size(); ++r) {
    const double v = table.number(r, predicted);
    if (v < 0.0) throw InputError(table.where(r, predicted), "a specific draft cannot be negative");
    rows.push_back({treatments[r], v, table.row_lines[r]});
  }
  PredictionTable out(table.file, std::move(rows));
  if (auto m = table.column("model"); m && !table.rows.empty()) {
    bool same = true;
    for (std::size_t r = 1; r < table.rows.size(); ++r) same = same && table.cell(r, *m) == table.cell(0, *m);
    if (same && !table.cell(0, *m).empty()) out.set_model(table.cell(0, *m));
  }
  return out;
}

std::string PredictionTable::model() const {
  if (!model_.empty()) return model_;
  return std::filesystem::path(file_).stem().string();
}

PredictionTable read_prediction_table(const std::string& path) { return prediction_table(csv::read_file(path)); }

}  // namespace draftlab::stats
