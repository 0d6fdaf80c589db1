#pragma once
// ASABE D497 implement draft (Harrigan and Rotz 1995): D = F_i [A + B S + C S^2] W T, D in N,
// S in km/h, W in m or in number of tools, T in cm. The parameters are in one data file,
// data/models/asabe_d497_table1.csv, with its sources; it is compiled into the library.
#include <array>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"

namespace draftlab::models {

struct AsabeImplement {
  std::string name;
  std::string width_unit;  // "tools" or "m"
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  std::array<double, 3> texture_factor{};  // F1 fine, F2 medium, F3 coarse
  double range_pct = 0.0;                  // the standard's expected spread of measured draft
  std::string confidence;
  std::string source;
};

// The table as shipped (data/models/asabe_d497_table1.csv).
std::vector<AsabeImplement> asabe_table();
// Parses a table in that format; errors name the file, line and column.
std::vector<AsabeImplement> parse_asabe_table(const std::string& csv_text, const std::string& file_name);
// Throws InputError naming the implement when it is not in the table.
AsabeImplement find_asabe_implement(const std::vector<AsabeImplement>& table, const std::string& name);

// D in N. texture_class 1..3; width in the implement's width unit.
double asabe_draft_N(const AsabeImplement& implement, int texture_class, double speed_kph, double width_units,
                     double depth_cm);

class AsabeModel : public DraftModel {
 public:
  // model_name is what name() reports ("asabe", "asabe-chisel").
  AsabeModel(std::string model_name, AsabeImplement implement)
      : model_name_(std::move(model_name)), implement_(std::move(implement)) {}
  std::string name() const override { return model_name_; }
  // One treatment is one tool; a width unit of metres takes the treatment's width. The
  // standard's range gives draft_ci_low_kN / draft_ci_high_kN.
  DraftPrediction predict(const Treatment& treatment, const Soil& soil) const override;

 private:
  std::string model_name_;
  AsabeImplement implement_;
};

}  // namespace draftlab::models
