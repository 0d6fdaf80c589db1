#pragma once
// A table of predictions and the one rule that joins it to measured runs, for every reader of
// predictions (compare, loop, log, study): a row for the run's block wins; a row without a block
// (an empty or absent `block`) holds for every block; a treatment predicted both for a block and
// for no block, or twice with different values, is refused naming both lines.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::stats {

struct Prediction {
  Treatment treatment;  // block 0: holds for every block
  double predicted_kN_per_cm = 0.0;
  long line = 0;  // in the predictions file (0: not from a file)
};

class PredictionTable {
 public:
  // Throws InputError naming both lines for a treatment (same block, or both without one)
  // predicted twice with different values, or predicted for a block and for no block.
  PredictionTable(std::string file, std::vector<Prediction> rows);

  const std::string& file() const { return file_; }
  const std::vector<Prediction>& rows() const { return rows_; }
  // The model that made them: the file's "model" column when every row names the same one,
  // else the file's name without its folder and extension.
  std::string model() const;
  void set_model(std::string model) { model_ = std::move(model); }
  // The prediction for this treatment's block if there is one, else the block-free one.
  const Prediction* find(const Treatment& treatment) const;

 private:
  std::string file_;
  std::vector<Prediction> rows_;
  std::string model_;
};

// Any CSV with the treatment columns and predicted_kN_per_cm (block optional or empty). A
// measured dataset that carries a predicted_kN_per_cm column is one too. InputError for a
// negative prediction, naming file, line and column.
PredictionTable prediction_table(const csv::Table& table);
PredictionTable read_prediction_table(const std::string& path);

// "speed 3 km/h, rake 30 deg, depth 15 cm" (+ block, width when they matter).
std::string describe_levels(const Treatment& t);

}  // namespace draftlab::stats
