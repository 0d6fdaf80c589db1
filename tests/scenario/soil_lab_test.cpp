// The soil lab's arithmetic and files, without simulations: the least-squares line and its
// standard errors, Mohr-Coulomb from shear and triaxial peaks, the targets file, the format-2
// calibration file, the bed-preparation text and the soil calibration's search and statement on
// a model of the lab.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/system.hpp"
#include "draftlab/scenario/soil_calibration.hpp"
#include "draftlab/scenario/soil_lab.hpp"
#include "draftlab/scenario/soil_lab_report.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/platen_bed.hpp"
#include "scratch.hpp"

using namespace draftlab::scenario;
using draftlab::InputError;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

std::string scratch(const std::string& name, const std::string& content) {
  return draftlab::testing::scratch_file("soil_lab", name, content);
}

// The InputError's location, or a failure when nothing was thrown.
draftlab::InputLocation error_of(const std::string& csv) {
  try {
    read_soil_targets(scratch("targets.csv", csv));
  } catch (const InputError& e) {
    return e.where();
  }
  ADD_FAILURE() << "no error for\n" << csv;
  return {};
}

}  // namespace

// Ordinary least squares by hand (x 0, 1, 2; y 0, 2, 1): b = Sxy / Sxx = 1 / 2, a = 1 - b = 0.5,
// SSR = 1.5 on 1 degree of freedom, s^2 = 1.5, se(b) = sqrt(s^2 / Sxx), se(a) = sqrt(s^2 (1/n + mean_x^2 / Sxx)),
// cov(a, b) = -mean_x s^2 / Sxx (the textbook formulas).
TEST(SoilLab, LineFitAndItsStandardErrorsByHand) {
  const LineFit f = fit_line({0, 1, 2}, {0, 2, 1});
  EXPECT_NEAR(f.slope, 0.5, 1e-12);
  EXPECT_NEAR(f.intercept, 0.5, 1e-12);
  EXPECT_NEAR(f.slope_se, std::sqrt(1.5 / 2), 1e-12);
  EXPECT_NEAR(f.intercept_se, std::sqrt(1.5 * (1.0 / 3 + 1.0 / 2)), 1e-12);  // mean x 1, Sxx 2
  EXPECT_NEAR(f.covariance, -1.5 / 2, 1e-12);
  const LineFit exact = fit_line({1, 2, 4}, {5, 8, 14});
  EXPECT_NEAR(exact.slope, 3, 1e-12);
  EXPECT_NEAR(exact.intercept, 2, 1e-12);
  EXPECT_NEAR(exact.slope_se, 0, 1e-9);
}

// Peaks on the Mohr-Coulomb line give back its c and phi: tau = c + sigma tan(phi) for the shear
// box; sigma1 = sigma3 Kp + 2 c sqrt(Kp), Kp = tan^2(45 + phi / 2), for the triaxial.
TEST(SoilLab, MohrCoulombFromExactPeaks) {
  const double c = 3, phi = 10;
  std::vector<double> sn = {10, 20, 40}, tau;
  for (double s : sn) tau.push_back(c + s * std::tan(phi * kDeg));
  const MohrCoulomb m = mohr_coulomb_from_shear(sn, tau);
  EXPECT_NEAR(m.cohesion_kPa, c, 1e-9);
  EXPECT_NEAR(m.friction_angle_deg, phi, 1e-9);
  const double kp = std::pow(std::tan((45 + phi / 2) * kDeg), 2);
  std::vector<double> s3 = {10, 20, 40}, s1;
  for (double s : s3) s1.push_back(s * kp + 2 * c * std::sqrt(kp));
  const MohrCoulomb t = mohr_coulomb_from_triaxial(s3, s1);
  EXPECT_NEAR(t.cohesion_kPa, c, 1e-9);
  EXPECT_NEAR(t.friction_angle_deg, phi, 1e-9);
  EXPECT_NEAR(t.friction_angle_se_deg, 0, 1e-6);
}

// Scatter about the line gives the slope's standard error through d atan(b) / db = 1 / (1 + b^2).
TEST(SoilLab, FrictionAngleErrorByTheDeltaMethod) {
  const LineFit f = fit_line({10, 20, 40}, {5, 9, 12});
  const MohrCoulomb m = mohr_coulomb_from_shear({10, 20, 40}, {5, 9, 12});
  EXPECT_NEAR(m.friction_angle_se_deg, f.slope_se / (1 + f.slope * f.slope) / kDeg, 1e-12);
  EXPECT_NEAR(m.cohesion_se_kPa, f.intercept_se, 1e-12);
  EXPECT_GT(m.friction_angle_se_deg, 0);
}

TEST(SoilLab, TheShippedThesisTargetsRead) {
  const auto t = read_soil_targets(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/soil_targets.csv");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].name, "bulk_density_kg_per_m3");
  EXPECT_DOUBLE_EQ(t[0].value, 1322.5);  // Table 5.1
  EXPECT_DOUBLE_EQ(t[1].value, 220.56);
  EXPECT_DOUBLE_EQ(t[2].value, 3);
  EXPECT_DOUBLE_EQ(t[3].value, 10);
  EXPECT_DOUBLE_EQ(t[4].value, 34);
}

TEST(SoilLab, BadTargetsNameFileLineAndField) {
  const std::string head = "target,value,uncertainty\n";
  auto w = error_of(head + "bulk_density_kg_per_m3,1300,50\ndraft_kN,1.0,0.1\n");
  EXPECT_EQ(w.line, 3);
  EXPECT_EQ(w.field, "target");
  EXPECT_NE(w.file.find("targets.csv"), std::string::npos);
  w = error_of(head + "bulk_density_kg_per_m3,-1300,50\n");
  EXPECT_EQ(w.line, 2);
  EXPECT_EQ(w.field, "value");
  w = error_of(head + "friction_angle_deg,95,3\n");
  EXPECT_EQ(w.field, "value");
  w = error_of(head + "cohesion_kPa,3,0\n");
  EXPECT_EQ(w.field, "uncertainty");
  w = error_of(head + "cohesion_kPa,3,1\ncohesion_kPa,4,1\n");
  EXPECT_EQ(w.line, 3);
  w = error_of(head + "cohesion_kPa,abc,1\n");
  EXPECT_EQ(w.field, "value");
  w = error_of("target,value\ncohesion_kPa,3\n");
  EXPECT_EQ(w.field, "uncertainty");
  w = error_of(head);
  EXPECT_EQ(w.field, "target");
}

TEST(SoilLab, PreparationText) {
  EXPECT_EQ(parse_preparation("none").mode, PlatenMode::none);
  const Preparation d = parse_preparation("density:1322.5");
  EXPECT_EQ(d.mode, PlatenMode::bulk_density);
  EXPECT_DOUBLE_EQ(d.target, 1322.5);
  EXPECT_EQ(to_string(d), "density:1322.5");
  EXPECT_EQ(parse_preparation("stress:50").mode, PlatenMode::stress);
  EXPECT_THROW(parse_preparation("density:-3"), InputError);
  EXPECT_THROW(parse_preparation("density:"), InputError);
  EXPECT_THROW(parse_preparation("squash:3"), InputError);
}

// A soil calibration file keeps every digit and the lab set-up; format 1 still reads.
TEST(SoilLab, SoilCalibrationFileRoundTrips) {
  Calibration c;
  c.format_version = 2;
  c.contact = {7.123456789012345, 0.2, 0.4321, 0.0612};
  c.fidelity = "fast";
  c.method = "soil-lab (screen + nelder-mead)";
  c.engine_version = "x";
  c.particle_density_kg_per_m3 = 2204.1666666666665;
  c.bed_preparation = "density:1322.5";
  c.lab_size = "small";
  c.strength_test = "shear";
  c.normal_stresses_kPa = {5, 15, 45};
  c.lab_seed = 7;
  c.comments = {"a table line"};
  const auto file = scratch("soil_cal.txt", "");
  write_calibration(file, c);
  const Calibration r = read_calibration(file);
  EXPECT_EQ(r.format_version, 2);
  EXPECT_EQ(r.contact.surface_energy_J_per_m2, c.contact.surface_energy_J_per_m2);
  EXPECT_EQ(r.particle_density_kg_per_m3, c.particle_density_kg_per_m3);
  EXPECT_EQ(r.bed_preparation, c.bed_preparation);
  EXPECT_EQ(r.lab_size, "small");
  EXPECT_EQ(r.strength_test, "shear");
  EXPECT_EQ(r.normal_stresses_kPa, c.normal_stresses_kPa);
  EXPECT_EQ(r.lab_seed, 7);
  const LabSetup s = lab_setup_from(r);
  EXPECT_EQ(s.fidelity.particle_density_kg_per_m3, c.particle_density_kg_per_m3);
  EXPECT_EQ(s.preparation.mode, PlatenMode::bulk_density);
  EXPECT_EQ(s.geometry.name, "small");
  // A format-2 key in a format-1 file is unknown there; a bad preparation names its line.
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string v1 = text;
  v1.replace(v1.find("calibration/2"), 13, "calibration/1");
  EXPECT_THROW(read_calibration(scratch("v1_with_soil.txt", v1)), InputError);
  std::string badprep = text;
  badprep.replace(badprep.find("density:1322.5"), 14, "density:-1");
  try {
    read_calibration(scratch("badprep.txt", badprep));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "bed_preparation");
    EXPECT_TRUE(e.where().line.has_value());
  }
}

// EEPA chosen in a format-2 file: read back, carried into the soil's interaction (dem::NormalLaw::eepa,
// no JKR beside it) and into the cache key, the lab walls kept non-adhesive; a ratio outside [0, 1),
// an EEPA field without it, or a surface energy beside it names its line and field.
TEST(SoilLab, EepaIsAChoiceOfTheCalibrationFile) {
  Calibration c;
  c.format_version = 2;
  c.contact = {0, 0.2, 0.5, 0.05};
  c.contact.normal_law = "eepa";
  c.contact.eepa_plasticity_ratio = 0.35;
  c.contact.eepa_adhesive_stiffness = 2e4;
  c.contact.eepa_constant_pull_off_N = 0.01;
  c.fidelity = "fast";
  c.method = "manual";
  c.engine_version = "x";
  const auto file = scratch("eepa_cal.txt", "");
  write_calibration(file, c);
  const Calibration r = read_calibration(file);
  EXPECT_EQ(r.contact.normal_law, "eepa");
  EXPECT_EQ(r.contact.eepa_plasticity_ratio, 0.35);
  EXPECT_EQ(r.contact.eepa_adhesive_stiffness, 2e4);
  EXPECT_EQ(r.contact.eepa_constant_pull_off_N, 0.01);
  EXPECT_NE(contact_text(r.contact), contact_text(ContactParameters{0, 0.2, 0.5, 0.05}));
  const Fidelity f = fidelity_preset("fast");
  const draftlab::dem::Interaction in = soil_interaction(r.contact, f, f.particle_radius_m);
  EXPECT_EQ(in.normal, draftlab::dem::NormalLaw::eepa);
  EXPECT_EQ(in.cohesion, draftlab::dem::Cohesion::none);
  EXPECT_EQ(in.eepa.plasticity_ratio, 0.35);
  EXPECT_EQ(in.eepa.adhesive_stiffness, 2e4);
  EXPECT_EQ(smooth_lab_wall(r.contact, f, f.particle_radius_m).normal, draftlab::dem::NormalLaw::hertz);
  std::ifstream in_file(file);
  const std::string text((std::istreambuf_iterator<char>(in_file)), std::istreambuf_iterator<char>());
  auto field_of = [&](const std::string& from, const std::string& to, const std::string& extra = "") {
    std::string t = text;
    if (!from.empty()) t.replace(t.find(from), from.size(), to);
    t += extra;
    try {
      read_calibration(scratch("eepa_bad.txt", t));
    } catch (const InputError& e) {
      EXPECT_TRUE(e.where().line.has_value());
      return e.where().field;
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of("eepa_plasticity_ratio = 0.35", "eepa_plasticity_ratio = 1.2"), "eepa_plasticity_ratio");
  EXPECT_EQ(field_of("normal_law = eepa", "normal_law = hertz"), "eepa_plasticity_ratio");
  EXPECT_EQ(field_of("normal_law = eepa", "normal_law = eep"), "normal_law");
  EXPECT_EQ(field_of("surface_energy_J_per_m2 = 0", "surface_energy_J_per_m2 = 5"), "surface_energy_J_per_m2");
}

// On a model of the lab whose figures are known functions of the parameters, the search meets
// targets that are consistent, and says which two cannot be met together when both depend on the
// same parameter in contradiction (friction angle 50 mu_s and repose 100 mu_s, asked 10 and 34:
// mu_s 0.2 against 0.34).
TEST(SoilLab, CalibrationMeetsConsistentTargetsAndNamesAConflict) {
  auto model = [](const ContactParameters& p) {
    SoilFigures f;
    f["cohesion_kPa"] = {0.5 * p.surface_energy_J_per_m2, 0.1, true};
    f["friction_angle_deg"] = {50 * p.static_friction, 0.5, true};
    f["cone_index_kPa"] = {1000 * p.rolling_friction + 20, 5, true};
    f["repose_angle_deg"] = {100 * p.static_friction, 0.5, true};
    return f;
  };
  std::vector<SoilTarget> consistent = {{"cohesion_kPa", 3, 0.5, "", 2},
                                        {"friction_angle_deg", 10, 1, "", 3},
                                        {"cone_index_kPa", 120, 10, "", 4}};
  SoilCalibrationSearch s;
  s.max_simulations = 60;
  const auto ok = calibrate_soil(model, consistent, s);
  for (const auto& r : ok.table) EXPECT_TRUE(r.met) << r.target.name << " z " << r.z << "\n" << ok.statement;
  EXPECT_NE(ok.statement.find("All 3 targets were met together"), std::string::npos) << ok.statement;
  EXPECT_LE(static_cast<int>(ok.runs.size()), 60);

  std::vector<SoilTarget> conflict = {{"friction_angle_deg", 10, 1, "", 2}, {"repose_angle_deg", 34, 1, "", 3}};
  const auto bad = calibrate_soil(model, conflict, s);
  EXPECT_FALSE(bad.table[0].met && bad.table[1].met);
  EXPECT_TRUE(bad.statement.find("could not be met together") != std::string::npos ||
              bad.statement.find("was met by no run") != std::string::npos)
      << bad.statement;
  // The table is the best run's figures against the targets.
  EXPECT_DOUBLE_EQ(bad.table[0].achieved.value, model(bad.best)["friction_angle_deg"].value);
}

// A set whose bed cannot be made (the platen's PreparationOutOfReach) is a run that misses
// every target, not the end of the calibration, as is one whose simulation is unstable: the search
// goes on and the best made run wins. The lab here is a line, phi = 50 mu_s, whose beds cannot be
// made above mu_s 0.5 and whose simulations blow up above 0.6 (the screen's second Halton point,
// mu_s 0.683, is one).
TEST(SoilLab, ASetWhoseBedCannotBeMadeIsARunThatMisses) {
  auto lab = [&](const ContactParameters& p) {
    if (p.static_friction > 0.6) throw draftlab::dem::InstabilityError("simulation unstable");
    if (p.static_friction > 0.5) throw PreparationOutOfReach("too stiff to compress");
    SoilFigures f;
    f["friction_angle_deg"] = {50 * p.static_friction, 0.5, true};
    return f;
  };
  SoilCalibrationSearch s;
  s.screen = 4;
  s.max_simulations = 20;
  const auto out = calibrate_soil(lab, {{"friction_angle_deg", 20, 1, "", 2}}, s);
  int unmade = 0;
  for (const auto& r : out.runs)
    if (!r.unmade.empty()) {
      ++unmade;
      EXPECT_TRUE(std::isinf(r.objective));
      EXPECT_TRUE(r.unmade == "too stiff to compress" || r.unmade == "simulation unstable") << r.unmade;
    }
  EXPECT_GT(unmade, 0);  // the screen's Halton points reach mu_s 0.5 and beyond
  EXPECT_EQ(out.runs.at(2).unmade, "simulation unstable");
  EXPECT_TRUE(out.runs[static_cast<std::size_t>(out.best_run - 1)].unmade.empty());
  EXPECT_TRUE(out.table[0].met) << out.statement;  // phi 20 at mu_s 0.4, inside the makeable half
}

// With an EEPA start the search's first parameter is the adhesive stiffness (the pull-off that grows
// with plastic overlap) over its box, the surface energy stays 0 (EEPA carries its own adhesion) and
// the plasticity ratio and constant pull-off stay the start's. A lab where c = 5e-5 k_adh kPa finds
// c = 3 kPa at k_adh 6e4.
TEST(SoilLab, AnEepaSearchVariesTheAdhesiveStiffness) {
  std::vector<ContactParameters> ran;
  auto lab = [&](const ContactParameters& p) {
    ran.push_back(p);
    SoilFigures f;
    f["cohesion_kPa"] = {5e-5 * p.eepa_adhesive_stiffness, 0.1, true};
    return f;
  };
  SoilCalibrationSearch s;
  s.start = {0, 0.2, 0.4, 0.06};
  s.start.normal_law = "eepa";
  s.start.eepa_adhesive_stiffness = 2e4;
  s.start.eepa_plasticity_ratio = 0.7;
  s.start.eepa_constant_pull_off_N = 0.01;
  s.screen = 4;
  s.max_simulations = 40;
  const auto out = calibrate_soil(lab, {{"cohesion_kPa", 3, 0.1, "", 2}}, s);
  const SoilParameterBox b;
  for (const auto& p : ran) {
    EXPECT_EQ(p.normal_law, "eepa");
    EXPECT_EQ(p.surface_energy_J_per_m2, 0);
    EXPECT_EQ(p.eepa_plasticity_ratio, 0.7);
    EXPECT_EQ(p.eepa_constant_pull_off_N, 0.01);
    EXPECT_GE(p.eepa_adhesive_stiffness, b.eepa_adhesive_stiffness_lo);
    EXPECT_LE(p.eepa_adhesive_stiffness, b.eepa_adhesive_stiffness_hi);
  }
  EXPECT_DOUBLE_EQ(ran[1].eepa_adhesive_stiffness, b.eepa_adhesive_stiffness_hi / 2);  // Halton k = 1, base 2
  EXPECT_TRUE(out.table[0].met) << out.statement;
  EXPECT_NEAR(out.best.eepa_adhesive_stiffness, 6e4, 2e3);  // c within 0.1 kPa of 3
}

// A calibration carried to other particles (Fidelity::scaled_from_radius_m, soiltest
// --particle-diameter-mm): the interaction at the calibration's spheres, then Thakur et al.'s
// stress-keeping rules (dem/scaling.hpp): JKR surface energy ~ d, EEPA adhesive stiffness ~ d^(2 -
// 3/2), constant pull-off ~ d^2; friction unchanged. The cache key says so.
TEST(SoilLab, ACalibrationCarriedToSmallerParticlesKeepsItsStresses) {
  Fidelity f = fidelity_preset("fast");
  const double r0 = f.particle_radius_m, r = 0.64 * r0;
  const draftlab::dem::Interaction at_r0 = soil_interaction({5, 0.2, 0.4, 0.06}, f, r0);
  const std::string key = describe(f);
  f.scaled_from_radius_m = r0;
  f.particle_radius_m = r;
  const draftlab::dem::Interaction carried = soil_interaction({5, 0.2, 0.4, 0.06}, f, r);
  EXPECT_NEAR(carried.surface_energy_J_per_m2, 0.64 * at_r0.surface_energy_J_per_m2, 1e-12);
  EXPECT_EQ(carried.static_friction, at_r0.static_friction);
  EXPECT_NE(describe(f).find("scaled_from_radius_m"), std::string::npos);
  EXPECT_EQ(key.find("scaled_from_radius_m"), std::string::npos);  // unchanged keys when not carried
  ContactParameters eepa{0, 0.2, 0.4, 0.06};
  eepa.normal_law = "eepa";
  eepa.eepa_adhesive_stiffness = 4e4;
  eepa.eepa_constant_pull_off_N = 0.02;
  const draftlab::dem::Interaction e = soil_interaction(eepa, f, r);
  EXPECT_NEAR(e.eepa.adhesive_stiffness, 4e4 * std::sqrt(0.64), 1e-9);
  EXPECT_NEAR(e.eepa.constant_pull_off_N, 0.02 * 0.64 * 0.64, 1e-15);
}

// The screen soil_screen hands to mpirun's ranks is the one calibrate_soil runs first, in its
// order: the start, then Halton points (bases 2, 3, 5: k = 1 is 1/2, 1/3, 1/5 of the box), as
// many as --screen and the budget allow.
TEST(SoilLab, TheSharedScreenIsTheOneTheSearchRunsFirst) {
  std::vector<ContactParameters> ran;
  auto lab = [&](const ContactParameters& p) {
    ran.push_back(p);
    SoilFigures f;
    f["friction_angle_deg"] = {50 * p.static_friction, 0.5, true};
    return f;
  };
  SoilCalibrationSearch s;
  s.screen = 4;
  s.max_simulations = 9;
  const auto screen = soil_screen(s);
  ASSERT_EQ(screen.size(), 4u);
  (void)calibrate_soil(lab, {{"friction_angle_deg", 30, 1, "", 2}}, s);
  ASSERT_GT(ran.size(), screen.size());  // the optimiser ran after it
  for (std::size_t k = 0; k < screen.size(); ++k) EXPECT_EQ(contact_text(screen[k]), contact_text(ran[k])) << k;
  EXPECT_EQ(contact_text(screen[0]), contact_text(s.start));
  const SoilParameterBox b;
  EXPECT_DOUBLE_EQ(screen[1].surface_energy_J_per_m2, b.gamma_lo + (b.gamma_hi - b.gamma_lo) / 2);
  EXPECT_DOUBLE_EQ(screen[1].static_friction, b.mu_s_lo + (b.mu_s_hi - b.mu_s_lo) / 3);
  EXPECT_DOUBLE_EQ(screen[1].rolling_friction, b.mu_r_lo + (b.mu_r_hi - b.mu_r_lo) / 5);
  s.max_simulations = 2;  // the budget cuts the screen
  EXPECT_EQ(soil_screen(s).size(), 2u);
}
