#include "draftlab/models/soil_file.hpp"

#include <cmath>
#include <set>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/models/soil_mechanics.hpp"

namespace draftlab::models {

namespace {

Soil apply(const csv::Table& t, const Soil& base) {
  const auto key_col = t.require_column("key");
  const auto value_col = t.require_column("value");
  Soil soil = base;
  std::set<std::string> seen;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& key = t.cell(r, key_col);
    if (!seen.insert(key).second) throw InputError(t.where(r, key_col), "key '" + key + "' is given twice");
    const double v = t.number(r, value_col);
    auto at_key = [&](const std::string& why) { return InputError({t.file, t.row_lines[r], key}, why); };
    if (key == "bulk_density_kg_per_m3")
      soil.bulk_density_kg_per_m3 = v;
    else if (key == "cohesion_kPa")
      soil.cohesion_kPa = v;
    else if (key == "friction_angle_deg")
      soil.friction_angle_deg = v;
    else if (key == "soil_metal_friction_angle_deg")
      soil.soil_metal_friction_angle_deg = v;
    else if (key == "adhesion_kPa")
      soil.adhesion_kPa = v;
    else if (key == "surcharge_kPa")
      soil.surcharge_kPa = v;
    else if (key == "texture_class") {
      if (v != std::floor(v)) throw at_key("must be 1 (fine), 2 (medium) or 3 (coarse)");
      soil.texture_class = static_cast<int>(v);
    } else if (key.rfind("extra.", 0) == 0 && key.size() > 6)
      soil.extra[key.substr(6)] = v;
    else
      throw InputError(
          t.where(r, key_col),
          "unknown soil key '" + key +
              "'; known: bulk_density_kg_per_m3, cohesion_kPa, friction_angle_deg, "
              "soil_metal_friction_angle_deg, adhesion_kPa, surcharge_kPa, texture_class, extra.NAME");
    // Range checks as the models apply them, but located at this line.
    if (auto p = find_soil_problem(soil)) throw InputError({t.file, t.row_lines[r], p->field}, p->why);
  }
  return soil;
}

}  // namespace

Soil parse_soil_csv(const std::string& text, const std::string& file_name, const Soil& base) {
  return apply(csv::parse(text, file_name), base);
}

Soil read_soil_file(const std::string& path, const Soil& base) { return apply(csv::read_file(path), base); }

}  // namespace draftlab::models
