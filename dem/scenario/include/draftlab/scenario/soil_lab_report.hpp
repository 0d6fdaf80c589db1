#pragma once
// The soil lab's set-up from a calibration file, and its figures as JSON (names carry their
// units: bulk_density_kg_per_m3, cohesion_kPa, friction_angle_deg, cone_index_kPa,
// repose_angle_deg, each with its standard error as NAME_se_UNIT where the test has one).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/repose.hpp"
#include "draftlab/scenario/soil_calibration.hpp"
#include "draftlab/scenario/soil_lab.hpp"

namespace draftlab::scenario {

// The lab set-up a calibration describes: its fidelity (unless `fidelity` is given), contact
// parameters, particle density, bed preparation, lab size and seed.
LabSetup lab_setup_from(const Calibration& c, const std::optional<std::string>& fidelity = {});
SoilLabPlan lab_plan_from(const Calibration& c);

// A flat JSON object built key by key, in order.
class JsonObject {
 public:
  JsonObject& number(const std::string& key, double v);  // non-finite: null
  JsonObject& integer(const std::string& key, long v);
  JsonObject& text(const std::string& key, const std::string& v);
  JsonObject& boolean(const std::string& key, bool v);
  JsonObject& numbers(const std::string& key, const std::vector<double>& v);
  JsonObject& raw(const std::string& key, const std::string& json);  // a nested value as written
  std::string str() const;  // pretty, two-space indent, trailing newline

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};
std::string json_string(const std::string& s);

// Each test's figures added to an object.
void add_sample(JsonObject& j, const SampleInfo& s);
void add_density(JsonObject& j, const DensityResult& r);
void add_shear(JsonObject& j, const ShearResult& r);
void add_triaxial(JsonObject& j, const TriaxialResult& r);
void add_cone(JsonObject& j, const ConeResult& r);
void add_repose(JsonObject& j, const ReposeResult& r);

// The target table as text (one line per target) and as a JSON array.
std::vector<std::string> table_lines(const std::vector<TargetRow>& rows);
std::string table_json(const std::vector<TargetRow>& rows);

}  // namespace draftlab::scenario
