#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "command.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/soil_lab_report.hpp"

namespace draftlab::app {

// Shared with `calibrate soil` (cmd_calibrate_soil.cpp).
std::vector<double> stress_list(const QCommandLineParser& p, const QString& option);
void write_json_file(const std::string& path, const std::string& json);

std::vector<double> stress_list(const QCommandLineParser& p, const QString& option) {
  std::vector<double> out;
  std::stringstream ss(to_std(p.value(option)));
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(item, &used);
      if (used == item.size() && std::isfinite(x) && x > 0) {
        out.push_back(x);
        continue;
      }
    } catch (const std::exception&) {
    }
    throw InputError({.field = "--" + to_std(option)}, "'" + item + "' is not a positive stress in kPa");
  }
  if (out.size() < 3) throw InputError({.field = "--" + to_std(option)}, "needs three or more stresses (kPa)");
  return out;
}

void write_json_file(const std::string& path, const std::string& json) {
  write_file_replacing(path, json);
}

namespace {

scenario::Calibration default_calibration() {
  // The thesis's Table 5.10 contact set on the preset's bed: what `predict --model dem` uses
  // without a calibration file.
  scenario::Calibration c;
  c.fidelity = "fast";
  return c;
}

}  // namespace

int cmd_soiltest(const QStringList& args) {
  QCommandLineParser p;
  p.addPositionalArgument("test", "density, shear, triaxial, cone or repose");
  p.addOption({"calibration", "calibration file (calibrate soil or calibrate repose; default thesis Table 5.10, "
                              "rained-in bed, particle density 1818 kg/m3)", "file"});
  p.addOption({"fidelity", "check, fast or thesis (default: the calibration's)", "name"});
  p.addOption({"json", "write the figures as JSON here", "file"});
  p.addOption({"lab-size", "standard or small (default: the calibration's)", "name"});
  p.addOption({"preparation", "override the bed's: none, density:KG_PER_M3 or stress:KPA", "text"});
  p.addOption({"particle-density", "override the particles' density (kg/m3)", "kg_per_m3"});
  p.addOption({"normal-stresses", "shear: normal stresses in kPa (default: the calibration's, 10,20,40)", "list"});
  p.addOption({"confining", "triaxial: confining pressures in kPa (default: the calibration's, 10,20,40)", "list"});
  p.addOption({"cone-diameter-mm", "cone: base diameter (default: scaled with the particles, 2 diameters)", "mm"});
  p.addOption({"asae-cone", "cone: the ASAE S313 12.83 mm cone the thesis used"});
  p.addOption({"container-width-mm", "cone: container width (default 10 cone diameters)", "mm"});
  p.addOption({"shear-speed", "shear: the ring's speed (default 0.05 m/s)", "m_per_s"});
  p.addOption({"triaxial-speed", "triaxial: the platen's speed (default 0.05 m/s)", "m_per_s"});
  p.addOption({"seed", "the samples' factory seed (default: the calibration's)", "n"});
  p.addOption({"threads", "OpenMP threads (0: the default)", "n", "0"});
  QStringList rest = args;
  const QString test = rest.size() > 1 && !rest[1].startsWith('-') ? rest.takeAt(1) : QString();
  int status = 0;
  if (!parse_or_exit(p, rest,
                     "Virtual soil-lab tests on the DEM soil, on samples of the same particles and preparation as "
                     "the tillage bin: bulk density, direct shear (c, phi), triaxial (cubical, c, phi), cone index "
                     "(ASAE S313 shape) and angle of repose. Prints the figures and writes them as JSON.",
                     status))
    return status;
  return guarded("soiltest", [&] {
    const std::string name = to_std(test);
    if (name != "density" && name != "shear" && name != "triaxial" && name != "cone" && name != "repose")
      throw InputError({.field = "test"}, "unknown test '" + name + "' (known: density, shear, triaxial, cone, repose)");
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    const std::string cal_file = p.isSet("calibration") ? to_std(p.value("calibration")) : "";
    scenario::Calibration cal = cal_file.empty() ? default_calibration() : scenario::read_calibration(cal_file);
    if (p.isSet("lab-size")) cal.lab_size = to_std(p.value("lab-size"));
    if (p.isSet("preparation")) cal.bed_preparation = to_std(p.value("preparation"));
    if (p.isSet("particle-density")) {
      const double rho = number_value(p, "particle-density");
      if (!(rho > 0 && rho < 20000)) throw InputError({.field = "--particle-density"}, "must lie in (0, 20000) kg/m3");
      cal.particle_density_kg_per_m3 = rho;
    }
    if (p.isSet("normal-stresses")) cal.normal_stresses_kPa = stress_list(p, "normal-stresses");
    if (p.isSet("confining")) cal.confining_kPa = stress_list(p, "confining");
    if (p.isSet("seed")) {
      const double s = number_value(p, "seed");
      if (!(s >= 0 && s == std::floor(s) && s < 1e15)) throw InputError({.field = "--seed"}, "must be a whole number >= 0");
      cal.lab_seed = static_cast<long>(s);
    }
    const std::optional<std::string> fidelity =
        p.isSet("fidelity") ? std::optional<std::string>(to_std(p.value("fidelity"))) : std::nullopt;
    scenario::LabSetup setup = scenario::lab_setup_from(cal, fidelity);
    setup.threads = static_cast<int>(number_value(p, "threads"));
    if (p.isSet("asae-cone")) setup.geometry.cone_diameter_d = 0;
    if (p.isSet("triaxial-speed")) {
      const double v = number_value(p, "triaxial-speed");
      if (!(v > 0 && v < 10)) throw InputError({.field = "--triaxial-speed"}, "must lie in (0, 10) m/s");
      setup.geometry.triaxial_speed_m_per_s = v;
    }
    if (p.isSet("shear-speed")) {
      const double v = number_value(p, "shear-speed");
      if (!(v > 0 && v < 10)) throw InputError({.field = "--shear-speed"}, "must lie in (0, 10) m/s");
      setup.geometry.shear_speed_m_per_s = v;
    }
    if (p.isSet("cone-diameter-mm")) {
      const double mm = number_value(p, "cone-diameter-mm");
      if (!(mm > 0)) throw InputError({.field = "--cone-diameter-mm"}, "must be positive");
      setup.geometry.cone_diameter_override_m = mm / 1000;
    }
    if (p.isSet("container-width-mm")) {
      const double mm = number_value(p, "container-width-mm");
      if (!(mm > 0)) throw InputError({.field = "--container-width-mm"}, "must be positive");
      setup.geometry.cone_container_override_m = mm / 1000;
    }
    if (name == "cone") {
      const double D = scenario::cone_diameter_m(setup), W = scenario::cone_container_width_m(setup);
      if (D >= W)
        throw InputError({.field = p.isSet("container-width-mm") ? "--container-width-mm" : "--cone-diameter-mm"},
                         "the cone (" + scenario::key_number(D * 1000) + " mm) is larger than the container (" +
                             scenario::key_number(W * 1000) + " mm wide)");
    }

    scenario::JsonObject j;
    j.text("test", name)
        .text("calibration", cal_file.empty() ? "none (thesis Table 5.10 contact set)" : cal_file)
        .text("fidelity", setup.fidelity.name)
        .text("lab_size", setup.geometry.name)
        .text("preparation", scenario::to_string(setup.preparation))
        .number("particle_density_kg_per_m3", setup.fidelity.particle_density_kg_per_m3)
        .number("particle_diameter_m", 2 * setup.fidelity.particle_radius_m)
        .number("surface_energy_J_per_m2", setup.contact.surface_energy_J_per_m2)
        .number("restitution", setup.contact.restitution)
        .number("static_friction", setup.contact.static_friction)
        .number("rolling_friction", setup.contact.rolling_friction)
        .integer("seed", static_cast<long>(setup.seed));
    std::string summary;
    char buf[512];
    if (name == "density") {
      const auto r = scenario::run_density_test(setup);
      scenario::add_density(j, r);
      std::snprintf(buf, sizeof buf,
                    "bulk density %.1f kg/m3 in the core (solid fraction %.4f; whole mould %.1f kg/m3), pre-consolidation %.2f kPa, "
                    "%ld particles in a %.3f m mould",
                    r.sample.bulk_density_kg_per_m3, r.sample.solid_fraction, r.sample.mould_bulk_density_kg_per_m3,
                    r.sample.preconsolidation_kPa, r.sample.particles, r.container_side_m);
      summary = buf;
    } else if (name == "shear") {
      const auto r = scenario::run_shear_test(setup, cal.normal_stresses_kPa);
      scenario::add_shear(j, r);
      for (const auto& c : r.curves) {
        std::snprintf(buf, sizeof buf, "normal %.2f kPa: peak %.3f kPa at %.1f mm, residual %.3f kPa\n",
                      c.normal_stress_kPa, c.peak_shear_kPa, c.peak_displacement_mm, c.residual_shear_kPa);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "peak: cohesion %.3f kPa (se %.3f), friction angle %.2f deg (se %.2f); residual: %.3f kPa, %.2f "
                    "deg; sample %.1f kg/m3",
                    r.peak.cohesion_kPa, r.peak.cohesion_se_kPa, r.peak.friction_angle_deg,
                    r.peak.friction_angle_se_deg, r.residual.cohesion_kPa, r.residual.friction_angle_deg,
                    r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else if (name == "triaxial") {
      const auto r = scenario::run_triaxial_test(setup, cal.confining_kPa);
      scenario::add_triaxial(j, r);
      for (const auto& pt : r.points) {
        std::snprintf(buf, sizeof buf, "sigma3 %.2f kPa: peak sigma1 %.2f kPa (deviator %.2f) at axial strain %.3f\n",
                      pt.confining_kPa, pt.peak_axial_kPa, pt.peak_deviator_kPa, pt.axial_strain_at_peak);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "cohesion %.3f kPa (se %.3f), friction angle %.2f deg (se %.2f) (cubical triaxial); sample %.1f "
                    "kg/m3",
                    r.fit.cohesion_kPa, r.fit.cohesion_se_kPa, r.fit.friction_angle_deg, r.fit.friction_angle_se_deg,
                    r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else if (name == "cone") {
      const auto r = scenario::run_cone_test(setup);
      scenario::add_cone(j, r);
      for (std::size_t i = 0; i < r.depth_mm.size(); ++i) {
        std::snprintf(buf, sizeof buf, "base depth %7.1f mm: %9.2f kPa\n", r.depth_mm[i], r.cone_index_kPa[i]);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "cone index %.2f kPa (se %.2f; cone %.2f mm %s, container %.3f m, bed %.3f m at %.1f kg/m3)",
                    r.cone_index_mean_kPa, r.cone_index_se_kPa, r.cone_diameter_m * 1000,
                    r.scaled_with_particles ? "scaled with the particles" : "as given", r.container_width_m,
                    r.bed_depth_m, r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else {
      scenario::ReposeOptions o;
      o.seed = setup.seed;
      o.threads = setup.threads;
      const auto r = scenario::run_repose(setup.fidelity, setup.contact, o);
      scenario::add_repose(j, r);
      std::snprintf(buf, sizeof buf, "angle of repose %.2f deg (se %.2f over %zu heaps)%s", r.mean_deg,
                    r.standard_error_deg, r.heaps.size(), r.standing ? ", a heap stood as a column" : "");
      summary = buf;
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    j.number("cpu_s", cpu_s).number("wall_s", wall_s);
    std::printf("soiltest %s (%s, %s lab): %s\ncost: %.1f s CPU, %.1f s wall\n", name.c_str(), setup.fidelity.name.c_str(),
                setup.geometry.name.c_str(), summary.c_str(), cpu_s, wall_s);
    if (p.isSet("json")) write_json_file(to_std(p.value("json")), j.str());
    return 0;
  });
}

}  // namespace draftlab::app
