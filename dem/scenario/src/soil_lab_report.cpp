#include "draftlab/scenario/soil_lab_report.hpp"

#include <cmath>
#include <cstdio>

#include "draftlab/scenario/cache.hpp"

namespace draftlab::scenario {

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

void add_sample(JsonWriter& j, const SampleInfo& s) {
  j.field("bulk_density_kg_per_m3", s.bulk_density_kg_per_m3)
      .field("mould_bulk_density_kg_per_m3", s.mould_bulk_density_kg_per_m3)
      .field("solid_fraction", s.solid_fraction)
      .field("preconsolidation_kPa", s.preconsolidation_kPa)
      .field("sample_height_m", s.height_m)
      .field("particles", s.particles)
      .field("platen_cycles", s.cycles)
      .field("preparation_target_met", s.target_met);
}

void add_density(JsonWriter& j, const DensityResult& r) {
  add_sample(j, r.sample);
  j.field("container_side_m", r.container_side_m).field("sphere_steps", r.sphere_steps);
}

void add_shear(JsonWriter& j, const ShearResult& r) {
  std::vector<double> sn, tp, tr, up;
  for (const ShearCurve& c : r.curves) {
    sn.push_back(c.normal_stress_kPa);
    tp.push_back(c.peak_shear_kPa);
    tr.push_back(c.residual_shear_kPa);
    up.push_back(c.peak_displacement_mm);
  }
  j.field("normal_stress_kPa", sn)
      .field("peak_shear_kPa", tp)
      .field("residual_shear_kPa", tr)
      .field("peak_displacement_mm", up)
      .field("cohesion_kPa", r.peak.cohesion_kPa)
      .field("cohesion_se_kPa", r.peak.cohesion_se_kPa)
      .field("friction_angle_deg", r.peak.friction_angle_deg)
      .field("friction_angle_se_deg", r.peak.friction_angle_se_deg)
      .field("residual_cohesion_kPa", r.residual.cohesion_kPa)
      .field("residual_cohesion_se_kPa", r.residual.cohesion_se_kPa)
      .field("residual_friction_angle_deg", r.residual.friction_angle_deg)
      .field("residual_friction_angle_se_deg", r.residual.friction_angle_se_deg)
      .field("box_length_m", r.box_length_m)
      .field("box_height_m", r.box_height_m);
  add_sample(j, r.sample);
  j.field("sphere_steps", r.sphere_steps).key("curves").begin_array();
  for (const ShearCurve& c : r.curves)
    j.begin_object()
        .field("displacement_mm", c.displacement_mm)
        .field("shear_kPa", c.shear_kPa)
        .field("normal_kPa", c.normal_kPa)
        .end_object();
  j.end_array();
}

void add_triaxial(JsonWriter& j, const TriaxialResult& r) {
  std::vector<double> s3, s1, q, e;
  for (const TriaxialPoint& p : r.points) {
    s3.push_back(p.confining_kPa);
    s1.push_back(p.peak_axial_kPa);
    q.push_back(p.peak_deviator_kPa);
    e.push_back(p.axial_strain_at_peak);
  }
  j.field("equivalent",
         "cubical (true) triaxial: six rigid frictionless walls, the four side walls servo-controlled to the "
         "confining pressure, the top platen driven down at a constant speed; c and phi from the peak deviator's "
         "Mohr circles (t = a + s sin phi)")
      .field("confining_kPa", s3)
      .field("peak_axial_kPa", s1)
      .field("peak_deviator_kPa", q)
      .field("axial_strain_at_peak", e)
      .field("cohesion_kPa", r.fit.cohesion_kPa)
      .field("cohesion_se_kPa", r.fit.cohesion_se_kPa)
      .field("friction_angle_deg", r.fit.friction_angle_deg)
      .field("friction_angle_se_deg", r.fit.friction_angle_se_deg)
      .field("side_m", r.side_m);
  add_sample(j, r.sample);
  j.field("sphere_steps", r.sphere_steps);
}

void add_cone(JsonWriter& j, const ConeResult& r) {
  j.field("cone_angle_deg", 30)
      .field("cone_diameter_mm", r.cone_diameter_m * 1000)
      .field("cone", r.scaled_with_particles ? "ASAE S313 shape (30 deg), base scaled with the particles"
                                            : "ASAE S313 shape (30 deg) at the size given")
      .field("container_width_m", r.container_width_m)
      .field("container_cone_diameters", r.container_width_m / r.cone_diameter_m)
      .field("bed_depth_m", r.bed_depth_m)
      .field("depth_mm", r.depth_mm)
      .field("cone_index_profile_kPa", r.cone_index_kPa)
      .field("cone_index_kPa", r.cone_index_mean_kPa)
      .field("cone_index_se_kPa", r.cone_index_se_kPa);
  add_sample(j, r.sample);
  j.field("sphere_steps", r.sphere_steps);
}

void add_repose(JsonWriter& j, const ReposeResult& r) {
  std::vector<double> heaps;
  for (const ReposeHeap& h : r.heaps) heaps.push_back(h.angle_deg);
  j.field("repose_angle_deg", r.mean_deg)
      .field("repose_angle_se_deg", r.standard_error_deg)
      .field("standing", r.standing)
      .field("heap_angles_deg", heaps)
      .field("sphere_steps", r.sphere_steps);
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

void add_table(JsonWriter& j, const std::vector<TargetRow>& rows) {
  j.begin_array();
  for (const TargetRow& r : rows)
    j.begin_object()
        .field("name", r.target.name)
        .field("target", r.target.value)
        .field("uncertainty", r.target.uncertainty)
        .field("achieved", r.achieved.value)
        .field("achieved_se", r.achieved.has_standard_error ? r.achieved.standard_error : NAN)
        .field("z", r.z)
        .field("met", r.met)
        .field("source", r.target.source)
        .end_object();
  j.end_array();
}

}  // namespace draftlab::scenario
