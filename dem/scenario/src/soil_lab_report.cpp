#include "draftlab/scenario/soil_lab_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "draftlab/scenario/cache.hpp"

namespace draftlab::scenario {
namespace {

std::string num(double v) { return std::isfinite(v) ? key_number(v) : "null"; }

std::string array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += num(v[i]);
  }
  return s + "]";
}

}  // namespace

LabSetup lab_setup_from(const Calibration& c, const std::optional<std::string>& fidelity) {
  LabSetup s;
  s.fidelity = fidelity_preset(fidelity ? *fidelity : (c.fidelity.empty() ? std::string("fast") : c.fidelity));
  s.fidelity.particle_density_kg_per_m3 = c.particle_density_kg_per_m3;
  s.contact = c.contact;
  s.preparation = parse_preparation(c.bed_preparation, "bed_preparation");
  s.geometry = lab_geometry(c.lab_size);
  s.seed = static_cast<std::uint64_t>(c.lab_seed);
  return s;
}

SoilLabPlan lab_plan_from(const Calibration& c) {
  return {c.strength_test, c.normal_stresses_kPa, c.confining_kPa};
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\', o += ch;
    else if (ch == '\n') o += "\\n";
    else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      o += buf;
    } else o += ch;
  }
  return o + "\"";
}

JsonObject& JsonObject::number(const std::string& key, double v) { return raw(key, num(v)); }
JsonObject& JsonObject::integer(const std::string& key, long v) { return raw(key, std::to_string(v)); }
JsonObject& JsonObject::text(const std::string& key, const std::string& v) { return raw(key, json_string(v)); }
JsonObject& JsonObject::boolean(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
JsonObject& JsonObject::numbers(const std::string& key, const std::vector<double>& v) { return raw(key, array(v)); }
JsonObject& JsonObject::raw(const std::string& key, const std::string& json) {
  items_.emplace_back(key, json);
  return *this;
}

std::string JsonObject::str() const {
  std::string s = "{\n";
  for (std::size_t i = 0; i < items_.size(); ++i)
    s += "  " + json_string(items_[i].first) + ": " + items_[i].second + (i + 1 < items_.size() ? ",\n" : "\n");
  return s + "}\n";
}

void add_sample(JsonObject& j, const SampleInfo& s) {
  j.number("bulk_density_kg_per_m3", s.bulk_density_kg_per_m3)
      .number("mould_bulk_density_kg_per_m3", s.mould_bulk_density_kg_per_m3)
      .number("solid_fraction", s.solid_fraction)
      .number("preconsolidation_kPa", s.preconsolidation_kPa)
      .number("sample_height_m", s.height_m)
      .integer("particles", s.particles)
      .integer("platen_cycles", s.cycles)
      .boolean("preparation_target_met", s.target_met);
}

void add_density(JsonObject& j, const DensityResult& r) {
  add_sample(j, r.sample);
  j.number("container_side_m", r.container_side_m).integer("sphere_steps", r.sphere_steps);
}

void add_shear(JsonObject& j, const ShearResult& r) {
  std::vector<double> sn, tp, tr, up;
  std::string curves = "[";
  for (std::size_t i = 0; i < r.curves.size(); ++i) {
    const ShearCurve& c = r.curves[i];
    sn.push_back(c.normal_stress_kPa);
    tp.push_back(c.peak_shear_kPa);
    tr.push_back(c.residual_shear_kPa);
    up.push_back(c.peak_displacement_mm);
    if (i) curves += ", ";
    curves += "{\"displacement_mm\": " + array(c.displacement_mm) +
              ", \"shear_kPa\": " + array(c.shear_kPa) + ", \"normal_kPa\": " + array(c.normal_kPa) + "}";
  }
  j.numbers("normal_stress_kPa", sn)
      .numbers("peak_shear_kPa", tp)
      .numbers("residual_shear_kPa", tr)
      .numbers("peak_displacement_mm", up)
      .number("cohesion_kPa", r.peak.cohesion_kPa)
      .number("cohesion_se_kPa", r.peak.cohesion_se_kPa)
      .number("friction_angle_deg", r.peak.friction_angle_deg)
      .number("friction_angle_se_deg", r.peak.friction_angle_se_deg)
      .number("residual_cohesion_kPa", r.residual.cohesion_kPa)
      .number("residual_cohesion_se_kPa", r.residual.cohesion_se_kPa)
      .number("residual_friction_angle_deg", r.residual.friction_angle_deg)
      .number("residual_friction_angle_se_deg", r.residual.friction_angle_se_deg)
      .number("box_length_m", r.box_length_m)
      .number("box_height_m", r.box_height_m);
  add_sample(j, r.sample);
  j.integer("sphere_steps", r.sphere_steps).raw("curves", curves + "]");
}

void add_triaxial(JsonObject& j, const TriaxialResult& r) {
  std::vector<double> s3, s1, q, e;
  for (const TriaxialPoint& p : r.points) {
    s3.push_back(p.confining_kPa);
    s1.push_back(p.peak_axial_kPa);
    q.push_back(p.peak_deviator_kPa);
    e.push_back(p.axial_strain_at_peak);
  }
  j.text("equivalent",
         "cubical (true) triaxial: six rigid frictionless walls, the four side walls servo-controlled to the "
         "confining pressure, the top platen driven down at a constant speed; c and phi from the peak deviator's "
         "Mohr circles (t = a + s sin phi)")
      .numbers("confining_kPa", s3)
      .numbers("peak_axial_kPa", s1)
      .numbers("peak_deviator_kPa", q)
      .numbers("axial_strain_at_peak", e)
      .number("cohesion_kPa", r.fit.cohesion_kPa)
      .number("cohesion_se_kPa", r.fit.cohesion_se_kPa)
      .number("friction_angle_deg", r.fit.friction_angle_deg)
      .number("friction_angle_se_deg", r.fit.friction_angle_se_deg)
      .number("side_m", r.side_m);
  add_sample(j, r.sample);
  j.integer("sphere_steps", r.sphere_steps);
}

void add_cone(JsonObject& j, const ConeResult& r) {
  j.number("cone_angle_deg", 30)
      .number("cone_diameter_mm", r.cone_diameter_m * 1000)
      .text("cone", r.scaled_with_particles ? "ASAE S313 shape (30 deg), base scaled with the particles"
                                            : "ASAE S313 shape (30 deg) at the size given")
      .number("container_width_m", r.container_width_m)
      .number("container_cone_diameters", r.container_width_m / r.cone_diameter_m)
      .number("bed_depth_m", r.bed_depth_m)
      .numbers("depth_mm", r.depth_mm)
      .numbers("cone_index_profile_kPa", r.cone_index_kPa)
      .number("cone_index_kPa", r.cone_index_mean_kPa)
      .number("cone_index_se_kPa", r.cone_index_se_kPa);
  add_sample(j, r.sample);
  j.integer("sphere_steps", r.sphere_steps);
}

void add_repose(JsonObject& j, const ReposeResult& r) {
  std::vector<double> heaps;
  for (const ReposeHeap& h : r.heaps) heaps.push_back(h.angle_deg);
  j.number("repose_angle_deg", r.mean_deg)
      .number("repose_angle_se_deg", r.standard_error_deg)
      .boolean("standing", r.standing)
      .numbers("heap_angles_deg", heaps)
      .integer("sphere_steps", r.sphere_steps);
}

std::vector<std::string> table_lines(const std::vector<TargetRow>& rows) {
  std::vector<std::string> out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-24s %12s %12s %14s %10s %7s  %s", "target", "measured", "uncertainty",
                "calibrated", "(se)", "z", "met");
  out.push_back(buf);
  for (const TargetRow& r : rows) {
    std::snprintf(buf, sizeof buf, "%-24s %12.4g %12.4g %14.6g %10s %7.2f  %s", r.target.name.c_str(), r.target.value,
                  r.target.uncertainty, r.achieved.value,
                  r.achieved.has_standard_error ? key_number(std::round(r.achieved.standard_error * 1e4) / 1e4).c_str()
                                                : "-",
                  r.z, r.met ? "yes" : "NO");
    out.push_back(buf);
  }
  return out;
}

std::string table_json(const std::vector<TargetRow>& rows) {
  std::string s = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TargetRow& r = rows[i];
    JsonObject o;
    o.text("name", r.target.name)
        .number("target", r.target.value)
        .number("uncertainty", r.target.uncertainty)
        .number("achieved", r.achieved.value)
        .number("achieved_se", r.achieved.has_standard_error ? r.achieved.standard_error : NAN)
        .number("z", r.z)
        .boolean("met", r.met)
        .text("source", r.target.source);
    std::string one = o.str();
    one.pop_back();  // the newline
    // Nested: indent by two more.
    std::string indented;
    for (char ch : one) indented += ch == '\n' ? std::string("\n    ") : std::string(1, ch);
    if (i) s += ", ";
    s += indented;
  }
  return s + "]";
}

}  // namespace draftlab::scenario
