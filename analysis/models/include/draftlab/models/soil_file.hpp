#pragma once
// Soil parameters overridden from a small CSV file of key,value rows (header `key,value`;
// '#' lines are comments). Keys are the members of draftlab::Soil:
//   bulk_density_kg_per_m3, cohesion_kPa, friction_angle_deg, soil_metal_friction_angle_deg,
//   adhesion_kPa, surcharge_kPa, texture_class
// and extra.NAME for a named extra parameter (e.g. extra.critical_depth_cm). Keys not given keep
// the base values (the thesis's Table 5.1 by default). An unknown key, a repeated key, a value
// that is not a number or one out of range is an InputError naming the file, line and key.
#include <string>

#include "draftlab/core/draft_model.hpp"

namespace draftlab::models {

Soil parse_soil_csv(const std::string& text, const std::string& file_name, const Soil& base = {});
Soil read_soil_file(const std::string& path, const Soil& base = {});

}  // namespace draftlab::models
