#include "draftlab/scenario/soil_lab.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/soil.hpp"

namespace draftlab::scenario {
namespace {

constexpr double kG = 9.81;
constexpr double kDeg = 180 / std::numbers::pi;

double particle_diameter_m(const Fidelity& f) { return 2 * bounding_radius_m(f, f.particle_radius_m); }

double mass_kg(const dem::System& s) {
  double m = 0;
  for (const dem::BodyState& b : s.bodies()) m += b.mass_kg;
  return m;
}

void append(dem::TriangleMesh& a, const dem::TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// A wall driven along its inward normal to hold a stress: in at up to v_max while the stress is
// below the target, out while above, proportionally within 50 % of it. The stress is a running
// mean over 2 ms (one step's force jumps as contacts open and close). A stiffer loop (20 %, 0.5 ms,
// v_max the shear speed) set the whole shear box rattling: the lower half's mean velocity swung by
// the ring's speed either way.
struct Servo {
  int surface = -1;
  dem::Vec3 inward;  // unit
  double stress_kPa = 0;
  void measure(const dem::System& s, double area_m2) {
    const double now = -s.surface_load(surface).force.dot(inward) / area_m2 / 1000;
    stress_kPa += std::min(1.0, s.time_step_s() / 2e-3) * (now - stress_kPa);
  }
  void drive(dem::System& s, double target_kPa, double v_max, const dem::Vec3& extra = dem::Vec3::Zero()) {
    const double e = (target_kPa - stress_kPa) / std::max(target_kPa, 0.1) / 0.5;
    s.set_motion(surface, {.velocity = inward * (v_max * std::clamp(e, -1.0, 1.0)) + extra});
  }
};

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}


// The cone (apex at the origin, base of radius r at z = r / tan 15 deg, the base's ring out to
// the shaft) and the shaft (a cylinder of radius rs from the base up `length`).
dem::TriangleMesh cone_mesh(double r, double rs, int segments) {
  dem::TriangleMesh m;
  const double h = r / std::tan(15.0 / kDeg);
  m.vertices.emplace_back(0, 0, 0);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h);
    m.vertices.emplace_back(rs * std::cos(a), rs * std::sin(a), h);
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int ri = 1 + 2 * i, rj = 1 + 2 * j;
    m.triangles.push_back({0, rj, ri});
    m.triangles.push_back({ri, rj, rj + 1});
    m.triangles.push_back({ri, rj + 1, ri + 1});
  }
  return m;
}

dem::TriangleMesh shaft_mesh(double rs, double z0, double z1, int segments) {
  dem::TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(rs * std::cos(a), rs * std::sin(a), z0);
    m.vertices.emplace_back(rs * std::cos(a), rs * std::sin(a), z1);
  }
  for (int i = 0; i < segments; ++i) {
    const int a = 2 * i, b = 2 * ((i + 1) % segments);
    m.triangles.push_back({a, b, a + 1});
    m.triangles.push_back({b, b + 1, a + 1});
  }
  return m;
}

}  // namespace

LabGeometry lab_geometry(const std::string& name) {
  LabGeometry g;
  g.name = name;
  if (name == "standard") return g;
  if (name == "small") {
    g.density_side_d = 6;
    g.shear_length_d = 8;
    g.shear_half_height_d = 2.5;
    g.triaxial_side_d = 6;
    g.triaxial_strain = 0.2;
    g.cone_container_diameters = 4;
    g.cone_bed_depth_d = 10;
    g.cone_speed_m_per_s = 0.1;
    return g;
  }
  throw InputError({.field = "--lab-size"}, "unknown lab size '" + name + "' (known: standard, small)");
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = static_cast<int>(x.size());
  if (x.size() != y.size() || x.size() < 2) throw std::invalid_argument("a line needs two or more points");
  const double n = static_cast<double>(x.size());
  const double mx = mean_of(x), my = mean_of(y);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) throw std::invalid_argument("a line needs two different x");
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (x.size() > 2) {
    double ssr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - f.intercept - f.slope * x[i];
      ssr += r * r;
    }
    const double s2 = ssr / (n - 2);
    f.slope_se = std::sqrt(s2 / sxx);
    f.intercept_se = std::sqrt(s2 * (1 / n + mx * mx / sxx));
    f.covariance = -mx * s2 / sxx;
  }
  return f;
}

MohrCoulomb mohr_coulomb_from_shear(const std::vector<double>& normal_kPa, const std::vector<double>& shear_kPa) {
  const LineFit l = fit_line(normal_kPa, shear_kPa);
  MohrCoulomb m;
  m.points = l.n;
  m.cohesion_kPa = l.intercept;
  m.cohesion_se_kPa = l.intercept_se;
  m.friction_angle_deg = std::atan(l.slope) * kDeg;
  m.friction_angle_se_deg = l.slope_se / (1 + l.slope * l.slope) * kDeg;  // d atan(b) / db
  return m;
}

MohrCoulomb mohr_coulomb_from_triaxial(const std::vector<double>& sigma3_kPa, const std::vector<double>& sigma1_kPa) {
  std::vector<double> s, t;
  for (std::size_t i = 0; i < sigma3_kPa.size() && i < sigma1_kPa.size(); ++i) {
    s.push_back((sigma1_kPa[i] + sigma3_kPa[i]) / 2);
    t.push_back((sigma1_kPa[i] - sigma3_kPa[i]) / 2);
  }
  const LineFit l = fit_line(s, t);
  MohrCoulomb m;
  m.points = l.n;
  const double b = std::clamp(l.slope, -0.999999, 0.999999);  // sin(phi)
  const double cos_phi = std::sqrt(1 - b * b);
  m.friction_angle_deg = std::asin(b) * kDeg;
  m.friction_angle_se_deg = l.slope_se / cos_phi * kDeg;
  m.cohesion_kPa = l.intercept / cos_phi;
  // c = a / sqrt(1 - b^2): dc/da = 1 / cos, dc/db = a b / cos^3.
  const double da = 1 / cos_phi, db = l.intercept * b / (cos_phi * cos_phi * cos_phi);
  m.cohesion_se_kPa = std::sqrt(std::max(0.0, da * da * l.intercept_se * l.intercept_se +
                                                  db * db * l.slope_se * l.slope_se + 2 * da * db * l.covariance));
  return m;
}

SampleInfo info_of(const PreparedSample& s) {
  return {s.bulk_density_kg_per_m3, s.mould_bulk_density_kg_per_m3, s.solid_fraction, s.preconsolidation_kPa,
          s.surface_z_m, s.particles, s.cycles, s.target_met};
}

DensityResult run_density_test(const LabSetup& setup) {
  const double side = setup.geometry.density_side_d * particle_diameter_m(setup.fidelity);
  const Container c{.length_m = side, .width_m = side, .sample_height_m = side, .walls = {}};
  const PreparedSample p = prepare_sample(setup.fidelity, setup.contact, setup.preparation, c, setup.seed, setup.threads);
  return {info_of(p), side, p.sphere_steps};
}

namespace {

// The shear box's dimensions for a set-up: the box's side, a half's height, the ring's travel.
struct ShearBox {
  double L = 0, hl = 0, travel = 0;
};
ShearBox shear_box(const LabSetup& setup) {
  const LabGeometry& g = setup.geometry;
  const double d = particle_diameter_m(setup.fidelity);
  const double L = g.shear_length_d * d;
  return {L, g.shear_half_height_d * d, g.shear_travel_fraction * L};
}

double triaxial_side_m(const LabSetup& setup) {
  return setup.geometry.triaxial_side_d * particle_diameter_m(setup.fidelity);
}

dem::System sample_copy(const LabSample& sample, int threads) {
  dem::System s = dem::System::read_checkpoint(sample.checkpoint);
  s.set_threads(threads);
  return s;
}

// A checkpoint of one process's own, removed with this object (run_shear_test, run_triaxial_test).
class ScratchCheckpoint {
 public:
  ScratchCheckpoint() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("draftlab_lab_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + ".dlckpt");
  }
  ~ScratchCheckpoint() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  ScratchCheckpoint(const ScratchCheckpoint&) = delete;
  ScratchCheckpoint& operator=(const ScratchCheckpoint&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string geometry_text(const LabGeometry& g) {
  std::string o = "name=" + g.name + ";";
  const auto n = [&](const char* k, double v) { o += std::string(k) + "=" + key_number(v) + ";"; };
  n("density_side_d", g.density_side_d);
  n("shear_length_d", g.shear_length_d);
  n("shear_half_height_d", g.shear_half_height_d);
  n("shear_travel_fraction", g.shear_travel_fraction);
  n("shear_speed_m_per_s", g.shear_speed_m_per_s);
  n("triaxial_side_d", g.triaxial_side_d);
  n("triaxial_strain", g.triaxial_strain);
  n("triaxial_speed_m_per_s", g.triaxial_speed_m_per_s);
  n("cone_diameter_d", g.cone_diameter_d);
  n("cone_container_diameters", g.cone_container_diameters);
  n("cone_bed_depth_d", g.cone_bed_depth_d);
  n("cone_speed_m_per_s", g.cone_speed_m_per_s);
  n("cone_diameter_override_m", g.cone_diameter_override_m);
  n("cone_container_override_m", g.cone_container_override_m);
  return o;
}

std::string preparation_text(const Preparation& p) {
  std::string o = to_string(p) + ";";
  const auto n = [&](const char* k, double v) { o += std::string(k) + "=" + key_number(v) + ";"; };
  n("platen_speed_m_per_s", p.platen_speed_m_per_s);
  n("seating_kPa", p.seating_kPa);
  n("max_stress_kPa", p.max_stress_kPa);
  n("max_overlap_ratio", p.max_overlap_ratio);
  n("density_tolerance", p.density_tolerance);
  n("max_cycles", p.max_cycles);
  n("hold_s", p.hold_s);
  n("rest_s", p.rest_s);
  return o;
}

}  // namespace

const char* to_string(StrengthTest t) { return t == StrengthTest::shear ? "shear" : "triaxial"; }

void check_strength_stresses(StrengthTest test, const std::vector<double>& stresses_kPa) {
  if (test == StrengthTest::shear) {
    if (stresses_kPa.size() < 3)
      throw InputError({.field = "--normal-stresses"}, "the shear box needs three or more normal stresses");
    for (double s : stresses_kPa)
      if (!(s > 0)) throw InputError({.field = "--normal-stresses"}, "normal stresses must be positive");
  } else {
    if (stresses_kPa.size() < 3)
      throw InputError({.field = "--confining"}, "the triaxial test needs three or more confining pressures");
    for (double s : stresses_kPa)
      if (!(s > 0)) throw InputError({.field = "--confining"}, "confining pressures must be positive");
  }
}

LabSample prepare_strength_sample(const LabSetup& setup, StrengthTest test, const std::filesystem::path& checkpoint) {
  LabSample out;
  Container c;
  if (test == StrengthTest::shear) {
    const ShearBox b = shear_box(setup);
    const double L = b.L, hl = b.hl, H = 2 * hl, travel = b.travel;
    const double top = 2.2 * H + particle_diameter_m(setup.fidelity);  // the ring holds the loose fill below the factory's plate
    c = Container{.length_m = L, .width_m = L, .sample_height_m = H, .walls = {}};
    c.walls = [&](dem::System& s, int wall) {
      // The lower box: floor, four walls to the shear plane, and the ledge beyond its far wall that the
      // soil carried over it rests on. The ring: four walls from the shear plane up, and its rim
      // (the wall's thickness) sliding over the lower box's near side.
      dem::TriangleMesh lo = dem::make_rectangle(2, 0, {0, 0, 0}, {L, L, 0});
      append(lo, dem::make_rectangle(0, 0, {0, 0, 0}, {0, L, hl}));
      append(lo, dem::make_rectangle(0, L, {0, 0, 0}, {0, L, hl}));
      append(lo, dem::make_rectangle(1, 0, {0, 0, 0}, {L, 0, hl}));
      append(lo, dem::make_rectangle(1, L, {0, 0, 0}, {L, 0, hl}));
      append(lo, dem::make_rectangle(2, hl, {L, 0, 0}, {L + 1.2 * travel, L, 0}));
      s.add_mesh(lo, wall, {}, "shear_lower");
      dem::TriangleMesh up = dem::make_rectangle(0, 0, {0, 0, hl}, {0, L, top});
      append(up, dem::make_rectangle(0, L, {0, 0, hl}, {0, L, top}));
      append(up, dem::make_rectangle(1, 0, {0, 0, hl}, {L, 0, top}));
      append(up, dem::make_rectangle(1, L, {0, 0, hl}, {L, 0, top}));
      append(up, dem::make_rectangle(2, hl, {-1.2 * travel, 0, 0}, {0, L, 0}));
      out.walls = s.add_mesh(up, wall, {}, "shear_ring");
    };
  } else {
    const double side = triaxial_side_m(setup);
    c = Container{.length_m = side, .width_m = side, .sample_height_m = side, .walls = {}};
    c.walls = [&](dem::System& s, int wall) { out.walls = s.add_box({0, 0, 0}, {side, side, 10 * side}, wall, true); };
  }
  const PreparedSample prepared =
      prepare_sample(setup.fidelity, setup.contact, setup.preparation, c, setup.seed, setup.threads);
  prepared.system.write_checkpoint(checkpoint);
  out.checkpoint = checkpoint;
  out.info = info_of(prepared);
  out.platen = prepared.platen;
  out.sphere_steps = prepared.sphere_steps;
  return out;
}

std::map<std::string, std::string> strength_sample_key_parts(const LabSetup& setup, StrengthTest test) {
  return {{"kind", "lab-sample/1"},
          {"test", to_string(test)},
          {"fidelity", describe(setup.fidelity)},
          {"contact", contact_text(setup.contact)},
          {"preparation", preparation_text(setup.preparation)},
          {"lab", geometry_text(setup.geometry)},
          {"seed", std::to_string(setup.seed)},
          {"model_source", model_source_id()}};
}

LabSample strength_sample_from_cache(const LabSetup& setup, StrengthTest test, const std::filesystem::path& dir) {
  const std::string key = cache_key(strength_sample_key_parts(setup, test));
  const std::string stem = "lab_" + fnv1a_hex(key);
  const std::filesystem::path ckpt = dir / (stem + ".dlckpt");
  const PredictionCache info_cache(dir);
  std::filesystem::create_directories(dir);
  // One maker per sample: another process on this folder (an MPI rank) waits here, then reads it.
  const FileLock maker = FileLock::wait(dir / (stem + ".lock"));
  if (const auto v = info_cache.find(key); v && std::filesystem::exists(ckpt)) {
    LabSample s;
    s.checkpoint = ckpt;
    s.info = {v->at("bulk_density_kg_per_m3"), v->at("mould_bulk_density_kg_per_m3"), v->at("solid_fraction"),
              v->at("preconsolidation_kPa"),   v->at("height_m"),
              static_cast<long>(v->at("particles")), static_cast<int>(v->at("cycles")), v->at("target_met") != 0};
    s.platen = static_cast<int>(v->at("platen"));
    s.walls = static_cast<int>(v->at("walls"));
    s.sphere_steps = static_cast<long>(v->at("sphere_steps"));
    return s;
  }
  LabSample s = prepare_strength_sample(setup, test, ckpt);  // written whole or not at all
  info_cache.store(key, {{"bulk_density_kg_per_m3", s.info.bulk_density_kg_per_m3},
                         {"mould_bulk_density_kg_per_m3", s.info.mould_bulk_density_kg_per_m3},
                         {"solid_fraction", s.info.solid_fraction},
                         {"preconsolidation_kPa", s.info.preconsolidation_kPa},
                         {"height_m", s.info.height_m},
                         {"particles", static_cast<double>(s.info.particles)},
                         {"cycles", s.info.cycles},
                         {"target_met", s.info.target_met ? 1.0 : 0.0},
                         {"platen", s.platen},
                         {"walls", s.walls},
                         {"sphere_steps", static_cast<double>(s.sphere_steps)}});
  return s;
}

ShearCurve shear_at(const LabSetup& setup, const LabSample& sample, double target) {
  const LabGeometry& g = setup.geometry;
  const ShearBox b = shear_box(setup);
  const double L = b.L, hl = b.hl, travel = b.travel;
  const int ring = sample.walls;
  const double v = g.shear_speed_m_per_s;
  const double v_servo = 0.5 * v;  // above the dilation rate (v tan psi)
  const int samples = 60;
  dem::System s = sample_copy(sample, setup.threads);
  ShearCurve curve;
  Servo platen{sample.platen, dem::Vec3(0, 0, -1)};
  platen.stress_kPa = 0;
  // Consolidated to the normal stress: until within 3 % of it for 0.03 s (at most 1 s).
  double within = 0;
  for (double t = 0; t < 1.0 && within < 0.03; t += s.time_step_s()) {
    platen.drive(s, target, setup.preparation.platen_speed_m_per_s);
    keep_step_stable(s, setup.fidelity);
    s.step();
    curve.sphere_steps += static_cast<long>(s.sphere_count());
    platen.measure(s, L * L);
    within = std::abs(platen.stress_kPa - target) <= 0.03 * target ? within + s.time_step_s() : 0;
  }
  s.set_motion(ring, {.velocity = dem::Vec3(v, 0, 0)});
  // Each sample a fixed stretch of travel; the forces are time means (the step may shrink).
  const double sample_s = travel / samples / v;
  double u = 0;
  for (int k = 0; k < samples; ++k) {
    double fx = 0, fz = 0;
    const double t0 = s.time_s(), t_end = t0 + sample_s;
    while (s.time_s() < t_end - 0.5 * s.time_step_s()) {
      platen.drive(s, target, v_servo, dem::Vec3(v, 0, 0));
      keep_step_stable(s, setup.fidelity);
      s.step();
      curve.sphere_steps += static_cast<long>(s.sphere_count());
      platen.measure(s, L * L);
      fx += s.surface_load(ring).force.x() * s.time_step_s();
      fz += s.surface_load(sample.platen).force.z() * s.time_step_s();
    }
    const double span = s.time_s() - t0;
    fx /= span, fz /= span;
    u += span * v;
    double above = 0;  // the soil's weight above the shear plane
    for (const dem::BodyState& body : s.bodies())
      if (body.position.z() > hl) above += body.mass_kg * kG;
    const double area = L * (L - u);
    curve.displacement_mm.push_back(u * 1000);
    curve.shear_kPa.push_back(-fx / area / 1000);
    curve.normal_kPa.push_back((fz + above) / area / 1000);
  }
  // Peak of the running mean over a tenth of the travel (one sample's force still rattles with
  // the few force chains a box of ten grains holds); residual over the last quarter.
  const std::size_t w = 3;
  std::size_t at = w;
  double best = -1e300;
  for (std::size_t i = w; i + w < curve.shear_kPa.size(); ++i) {
    double m = 0;
    for (std::size_t k = i - w; k <= i + w; ++k) m += curve.shear_kPa[k] / (2 * w + 1);
    if (m > best) best = m, at = i;
  }
  curve.peak_shear_kPa = best;
  curve.peak_displacement_mm = curve.displacement_mm[at];
  curve.normal_stress_kPa = 0;
  for (std::size_t k = at - w; k <= at + w; ++k) curve.normal_stress_kPa += curve.normal_kPa[k] / (2 * w + 1);
  const std::size_t from = curve.shear_kPa.size() * 3 / 4;
  std::vector<double> tail(curve.shear_kPa.begin() + static_cast<long>(from), curve.shear_kPa.end());
  curve.residual_shear_kPa = mean_of(tail);
  return curve;
}

ShearResult shear_result(const LabSetup& setup, const LabSample& sample, std::vector<ShearCurve> curves) {
  const ShearBox b = shear_box(setup);
  ShearResult out;
  out.sample = sample.info;
  out.box_length_m = b.L;
  out.box_height_m = 2 * b.hl;
  out.sphere_steps = sample.sphere_steps;
  for (const ShearCurve& cv : curves) out.sphere_steps += cv.sphere_steps;
  out.curves = std::move(curves);
  std::vector<double> sn, tp, sr, tr;
  for (const ShearCurve& cv : out.curves) {
    sn.push_back(cv.normal_stress_kPa);
    tp.push_back(cv.peak_shear_kPa);
    sr.push_back(mean_of(std::vector<double>(cv.normal_kPa.begin() + static_cast<long>(cv.normal_kPa.size() * 3 / 4),
                                             cv.normal_kPa.end())));
    tr.push_back(cv.residual_shear_kPa);
  }
  out.peak = mohr_coulomb_from_shear(sn, tp);
  out.residual = mohr_coulomb_from_shear(sr, tr);
  return out;
}

ShearResult run_shear_test(const LabSetup& setup, const std::vector<double>& normal_stresses_kPa) {
  check_strength_stresses(StrengthTest::shear, normal_stresses_kPa);
  const ScratchCheckpoint scratch;
  const LabSample sample = prepare_strength_sample(setup, StrengthTest::shear, scratch.path());
  std::vector<ShearCurve> curves;
  for (double target : normal_stresses_kPa) curves.push_back(shear_at(setup, sample, target));
  return shear_result(setup, sample, std::move(curves));
}

TriaxialPoint triaxial_at(const LabSetup& setup, const LabSample& sample, double sigma3) {
  const LabGeometry& g = setup.geometry;
  const int first = sample.walls;
  const int platen = sample.platen;
  const double v_servo = 0.5 * g.triaxial_speed_m_per_s;
  dem::System s = sample_copy(sample, setup.threads);
  long steps = 0;
  const double M = mass_kg(s);
  std::vector<Servo> sides = {{first, dem::Vec3(1, 0, 0)},
                              {first + 1, dem::Vec3(-1, 0, 0)},
                              {first + 2, dem::Vec3(0, 1, 0)},
                              {first + 3, dem::Vec3(0, -1, 0)}};
  Servo top{platen, dem::Vec3(0, 0, -1)};
  auto dims = [&](double& lx, double& ly, double& h) {
    lx = s.plane(first + 1).point.x() - s.plane(first).point.x();
    ly = s.plane(first + 3).point.y() - s.plane(first + 2).point.y();
    h = s.plane(platen).point.z();
  };
  auto measure = [&] {
    double lx, ly, h;
    dims(lx, ly, h);
    sides[0].measure(s, ly * h);
    sides[1].measure(s, ly * h);
    sides[2].measure(s, lx * h);
    sides[3].measure(s, lx * h);
    top.measure(s, lx * ly);
  };
  // Isotropic consolidation to sigma3 (every wall within 3 % for 0.03 s, at most 1 s).
  double within = 0;
  for (double t = 0; t < 1.0 && within < 0.03; t += s.time_step_s()) {
    for (Servo& w : sides) w.drive(s, sigma3, setup.preparation.platen_speed_m_per_s);
    top.drive(s, sigma3, setup.preparation.platen_speed_m_per_s);
    keep_step_stable(s, setup.fidelity);
    s.step();
    steps += static_cast<long>(s.sphere_count());
    measure();
    bool ok = std::abs(top.stress_kPa - sigma3) <= 0.03 * sigma3;
    for (const Servo& w : sides) ok = ok && std::abs(w.stress_kPa - sigma3) <= 0.03 * sigma3;
    within = ok ? within + s.time_step_s() : 0;
  }
  double lx, ly, h0;
  dims(lx, ly, h0);
  s.set_motion(platen, {.velocity = dem::Vec3(0, 0, -g.triaxial_speed_m_per_s)});
  const int samples = 60;
  const double sample_s = g.triaxial_strain * h0 / samples / g.triaxial_speed_m_per_s;
  TriaxialPoint best{sigma3, 0, -1e300, 0, 0};
  std::vector<double> q_series, s1_series, s3_series, strain;
  for (int k = 0; k < samples; ++k) {
    // Time means (the step may shrink as the sample stiffens).
    double fz = 0, s3 = 0;
    const double t0 = s.time_s(), t_end = t0 + sample_s;
    while (s.time_s() < t_end - 0.5 * s.time_step_s()) {
      for (Servo& w : sides) w.drive(s, sigma3, v_servo);
      keep_step_stable(s, setup.fidelity);
      s.step();
      steps += static_cast<long>(s.sphere_count());
      measure();
      fz += s.surface_load(platen).force.z() * s.time_step_s();
      for (const Servo& w : sides) s3 += w.stress_kPa / 4 * s.time_step_s();
    }
    const double span = s.time_s() - t0;
    fz /= span, s3 /= span;
    double h;
    dims(lx, ly, h);
    // sigma1 at mid-height: the platen's stress plus half the sample's weight per area.
    const double s1 = fz / (lx * ly) / 1000 + M * kG / (lx * ly) / 2 / 1000;
    s1_series.push_back(s1);
    s3_series.push_back(s3);
    q_series.push_back(s1 - s3);
    strain.push_back((h0 - h) / h0);
  }
  for (std::size_t i = 1; i + 1 < q_series.size(); ++i) {
    const double q = (q_series[i - 1] + q_series[i] + q_series[i + 1]) / 3;
    if (q > best.peak_deviator_kPa) {
      best.peak_deviator_kPa = q;
      best.confining_kPa = (s3_series[i - 1] + s3_series[i] + s3_series[i + 1]) / 3;
      best.peak_axial_kPa = best.confining_kPa + q;
      best.axial_strain_at_peak = strain[i];
    }
  }
  best.sphere_steps = steps;
  return best;
}

TriaxialResult triaxial_result(const LabSetup& setup, const LabSample& sample, std::vector<TriaxialPoint> points) {
  TriaxialResult out;
  out.sample = sample.info;
  out.side_m = triaxial_side_m(setup);
  out.sphere_steps = sample.sphere_steps;
  for (const TriaxialPoint& p : points) out.sphere_steps += p.sphere_steps;
  out.points = std::move(points);
  std::vector<double> s3, s1;
  for (const TriaxialPoint& p : out.points) s3.push_back(p.confining_kPa), s1.push_back(p.peak_axial_kPa);
  out.fit = mohr_coulomb_from_triaxial(s3, s1);
  return out;
}

TriaxialResult run_triaxial_test(const LabSetup& setup, const std::vector<double>& confining_kPa) {
  check_strength_stresses(StrengthTest::triaxial, confining_kPa);
  const ScratchCheckpoint scratch;
  const LabSample sample = prepare_strength_sample(setup, StrengthTest::triaxial, scratch.path());
  std::vector<TriaxialPoint> points;
  for (double sigma3 : confining_kPa) points.push_back(triaxial_at(setup, sample, sigma3));
  return triaxial_result(setup, sample, std::move(points));
}

double cone_diameter_m(const LabSetup& setup) {
  const LabGeometry& g = setup.geometry;
  if (g.cone_diameter_override_m > 0) return g.cone_diameter_override_m;
  return g.cone_diameter_d > 0 ? g.cone_diameter_d * particle_diameter_m(setup.fidelity) : 0.01283;
}

double cone_container_width_m(const LabSetup& setup) {
  const LabGeometry& g = setup.geometry;
  return g.cone_container_override_m > 0 ? g.cone_container_override_m
                                         : g.cone_container_diameters * cone_diameter_m(setup);
}

ConeResult run_cone_test(const LabSetup& setup) {
  const LabGeometry& g = setup.geometry;
  const double D = cone_diameter_m(setup), W = cone_container_width_m(setup);
  const double d = particle_diameter_m(setup.fidelity);
  if (!(D > 0) || D >= W)
    throw InputError({.field = "--cone-diameter-mm"}, "the cone (" + key_number(D * 1000) +
                                                          " mm) does not fit in the container (" +
                                                          key_number(W * 1000) + " mm wide)");
  ConeResult out;
  out.cone_diameter_m = D;
  out.scaled_with_particles = !(g.cone_diameter_override_m > 0) && g.cone_diameter_d > 0;
  out.container_width_m = W;
  out.bed_depth_m = g.cone_bed_depth_d * d;
  const Container c{.length_m = W, .width_m = W, .sample_height_m = out.bed_depth_m, .walls = {}};
  PreparedSample prepared =
      prepare_sample(setup.fidelity, setup.contact, setup.preparation, c, setup.seed, setup.threads);
  out.sample = info_of(prepared);
  out.sphere_steps = prepared.sphere_steps;
  dem::System& s = prepared.system;
  const double r = D / 2, rs = r * 9.53 / 12.83;  // ASAE S313: the 12.83 mm cone's 9.53 mm shaft
  const double h_cone = r / std::tan(15.0 / kDeg);
  const double surface = prepared.surface_z_m;
  const double tip0 = surface + 0.25 * d;
  dem::TriangleMesh cone = cone_mesh(r, rs, 32);
  cone.translate({W / 2, W / 2, tip0});
  dem::TriangleMesh shaft = shaft_mesh(rs, h_cone, h_cone + surface + 0.3, 32);
  shaft.translate({W / 2, W / 2, tip0});
  const dem::Vec3 vel(0, 0, -g.cone_speed_m_per_s);
  const int cone_id = s.add_mesh(cone, prepared.steel, {.velocity = vel}, "cone");
  s.add_mesh(shaft, prepared.steel, {.velocity = vel}, "cone_shaft");
  // Down until the tip is two particle diameters above the floor; the force averaged over each
  // half cone diameter of travel.
  const double step_m = D / 2;
  const double tip_end = 2 * d;
  const double base_area = std::numbers::pi * r * r;
  const double interval_s = step_m / g.cone_speed_m_per_s;
  double tip = tip0;
  std::vector<double> in_soil;
  while (tip - step_m >= tip_end) {
    // A time mean over the interval (the step may shrink as the cone loads the bed).
    double fz = 0;
    const double t0 = s.time_s(), t_end = t0 + interval_s;
    while (s.time_s() < t_end - 0.5 * s.time_step_s()) {
      keep_step_stable(s, setup.fidelity);
      s.step();
      out.sphere_steps += static_cast<long>(s.sphere_count());
      fz += s.surface_load(cone_id).force.z() * s.time_step_s();
    }
    const double span = s.time_s() - t0;
    fz /= span;
    tip -= span * g.cone_speed_m_per_s;
    const double base_depth = surface - (tip + h_cone) - step_m / 2;  // at the interval's middle
    const double ci = fz / base_area / 1000;
    out.depth_mm.push_back(base_depth * 1000);
    out.cone_index_kPa.push_back(ci);
    if (base_depth >= 0) in_soil.push_back(ci);
  }
  if (in_soil.empty())
    throw InputError({.field = "--cone-diameter-mm"}, "the bed (" + key_number(out.bed_depth_m * 1000) +
                                                          " mm) is too shallow for the cone's base to enter it");
  out.cone_index_mean_kPa = mean_of(in_soil);
  if (in_soil.size() > 1) {
    double ss = 0;
    for (double x : in_soil) ss += (x - out.cone_index_mean_kPa) * (x - out.cone_index_mean_kPa);
    out.cone_index_se_kPa = std::sqrt(ss / static_cast<double>(in_soil.size() - 1) / static_cast<double>(in_soil.size()));
  }
  return out;
}

}  // namespace draftlab::scenario
