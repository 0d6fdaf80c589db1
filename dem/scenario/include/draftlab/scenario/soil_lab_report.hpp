#pragma once
// The soil lab's set-up from a calibration file, and its figures as JSON (names carry their
// units: bulk_density_kg_per_m3, cohesion_kPa, friction_angle_deg, cone_index_kPa,
// repose_angle_deg, each with its standard error as NAME_se_UNIT where the test has one).
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/json.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/repose.hpp"
#include "draftlab/scenario/soil_calibration.hpp"
#include "draftlab/scenario/soil_lab.hpp"

namespace draftlab::scenario {

// The lab set-up a calibration describes: its fidelity (unless `fidelity` is given), contact
// parameters, particle density, bed preparation, lab size and seed.
LabSetup lab_setup_from(const Calibration& c, const std::optional<std::string>& fidelity = {});
SoilLabPlan lab_plan_from(const Calibration& c);

// Each test's figures written as fields of the object `j` has open (core's one JSON writer).
void add_sample(JsonWriter& j, const SampleInfo& s);
void add_density(JsonWriter& j, const DensityResult& r);
void add_shear(JsonWriter& j, const ShearResult& r);
void add_triaxial(JsonWriter& j, const TriaxialResult& r);
void add_cone(JsonWriter& j, const ConeResult& r);
void add_repose(JsonWriter& j, const ReposeResult& r);

// The target table as text (one line per target), and as a JSON array written as `j`'s next value.
std::vector<std::string> table_lines(const std::vector<TargetRow>& rows);
void add_table(JsonWriter& j, const std::vector<TargetRow>& rows);

}  // namespace draftlab::scenario
