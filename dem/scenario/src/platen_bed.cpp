#include "draftlab/scenario/platen_bed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/factory.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"

namespace draftlab::scenario {
namespace {

double max_scale(const Fidelity& f) { return f.size.kind == SizeKind::fixed ? f.size.scale : f.size.max_scale; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double total_mass_kg(const dem::System& s) {
  double m = 0;
  for (const dem::BodyState& b : s.bodies()) m += b.mass_kg;
  return m;
}

double highest_top_m(const dem::System& s) {
  double top = 0;
  const auto pos = s.sphere_positions();
  const auto rad = s.sphere_radii();
  for (std::size_t i = 0; i < pos.size(); ++i) top = std::max(top, pos[i].z() + rad[i]);
  return top;
}

// The bulk density of the core, one particle diameter in from the walls, the floor and the
// surface (where a flat wall orders the packing and leaves it looser). Single spheres count with
// the part of their volume inside (a fixed lattice of points in each sphere crossing the core's
// faces, so that the layers a wall orders do not bias the count); clumps by their centres.
double core_density(const dem::System& s, const Fidelity& f, const Container& c, double surface_z, double d) {
  const dem::Vec3 lo(d, d, d), hi(c.length_m - d, c.width_m - d, surface_z - d);
  if (!(hi.x() > lo.x() && hi.y() > lo.y() && hi.z() > lo.z())) return 0;
  const double volume = (hi - lo).prod();
  double mass = 0;
  if (f.spheres_per_particle != 1) {
    for (const dem::BodyState& b : s.bodies())
      if ((b.position.array() > lo.array()).all() && (b.position.array() < hi.array()).all()) mass += b.mass_kg;
    return mass / volume;
  }
  static const std::vector<dem::Vec3> lattice = [] {
    std::vector<dem::Vec3> p;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < 10; ++k) {
          const dem::Vec3 q(-0.9 + 0.2 * i, -0.9 + 0.2 * j, -0.9 + 0.2 * k);
          if (q.squaredNorm() <= 1) p.push_back(q);
        }
    return p;
  }();
  const auto pos = s.sphere_positions();
  const auto rad = s.sphere_radii();
  const double rho = f.particle_density_kg_per_m3;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const double r = rad[i], v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const dem::Vec3& x = pos[i];
    if (((x.array() - r) >= lo.array()).all() && ((x.array() + r) <= hi.array()).all()) {
      mass += rho * v;
    } else if (((x.array() + r) > lo.array()).all() && ((x.array() - r) < hi.array()).all()) {
      int in = 0;
      for (const dem::Vec3& q : lattice) {
        const dem::Vec3 y = x + r * q;
        in += (y.array() > lo.array()).all() && (y.array() < hi.array()).all();
      }
      mass += rho * v * in / static_cast<double>(lattice.size());
    }
  }
  return mass / volume;
}

void default_walls(dem::System& s, int wall, const Container& c) {
  s.add_box({0, 0, 0}, {c.length_m, c.width_m, 10 * c.sample_height_m}, wall, true);
}

// Steps with a running mean of the platen's stress (the force of one step jumps as contacts
// open and close): an exponential average over about half a millisecond.
struct PlatenGauge {
  dem::System& s;
  int platen;
  double area_m2;
  long& sphere_steps;
  const Fidelity& f;
  double stress_kPa = 0;
  double peak_kPa = 0;
  void step() {
    keep_step_stable(s, f);
    s.step();
    sphere_steps += static_cast<long>(s.sphere_count());
    const double a = std::min(1.0, s.time_step_s() / 5e-4);
    stress_kPa += a * (platen_stress_kPa(s, platen, area_m2) - stress_kPa);
  }
  void move(double vz) { s.set_motion(platen, {.velocity = dem::Vec3(0, 0, vz)}); }
};

}  // namespace

Preparation parse_preparation(const std::string& text, const std::string& field) {
  Preparation p;
  if (text == "none" || text == "rained") return p;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  double v = 0;
  bool ok = colon != std::string::npos;
  if (ok) {
    try {
      std::size_t used = 0;
      v = std::stod(text.substr(colon + 1), &used);
      ok = used == text.size() - colon - 1 && std::isfinite(v) && v > 0;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (ok && kind == "density" && v < 20000) p.mode = PlatenMode::bulk_density;
  else if (ok && kind == "stress" && v < 1e5) p.mode = PlatenMode::stress;
  else
    throw InputError({.field = field}, "expected none, density:KG_PER_M3 or stress:KPA (a positive number), got '" +
                                           text + "'");
  p.target = v;
  return p;
}

std::string to_string(const Preparation& p) {
  switch (p.mode) {
    case PlatenMode::bulk_density: return "density:" + key_number(p.target);
    case PlatenMode::stress: return "stress:" + key_number(p.target);
    case PlatenMode::none: break;
  }
  return "none";
}

dem::Interaction smooth_lab_wall(const ContactParameters& p, const Fidelity& f, double particle_radius_m) {
  dem::Interaction in = soil_interaction(p, f, particle_radius_m);
  in.cohesion = dem::Cohesion::none;
  in.surface_energy_J_per_m2 = 0;
  in.cohesion_energy_density_J_per_m3 = 0;
  in.static_friction = 0;
  in.rolling_friction = 0;
  in.normal = dem::NormalLaw::hertz;
  return in;
}

double platen_stress_kPa(const dem::System& s, int platen, double area_m2) {
  return s.surface_load(platen).force.z() / area_m2 / 1000;
}

double plane_z_m(const dem::System& s, int plane) { return s.plane(plane).point.z(); }

PreparedSample prepare_sample(const Fidelity& f, const ContactParameters& p, const Preparation& prep,
                              const Container& c, std::uint64_t seed, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = f.particle_radius_m;
  const double rb = bounding_radius_m(f, R) * max_scale(f);
  SoilIds ids;
  PreparedSample out{make_soil_system(p, f, R, ids, threads), ids.soil, ids.steel, -1, -1, c};
  dem::System& s = out.system;
  dem::Material wall = steel_material();
  wall.name = "lab_wall";
  out.wall = s.add_material(wall);
  s.set_interaction(ids.soil, out.wall, smooth_lab_wall(p, f, R));
  if (c.walls) c.walls(s, out.wall);
  else default_walls(s, out.wall, c);

  const double area = c.length_m * c.width_m;
  const double plan_fraction =
      prep.mode == PlatenMode::bulk_density ? prep.target / f.particle_density_kg_per_m3 : f.fill_solid_fraction;
  const long count = static_cast<long>(std::lround(area * c.sample_height_m * plan_fraction / mean_particle_volume_m3(f)));
  if (count < 1) throw InputError({.field = "container"}, "the container holds no particle of this preset");
  FactorySpec fs;
  fs.count = count;
  fs.size = f.size;
  fs.bounding_radius_m = bounding_radius_m(f, R);
  fs.seed = seed;
  const double plate_z = 1.8 * c.sample_height_m + rb;
  if (f.fill_rate_per_s > 0) {
    // Rained in as the preset's bin is: its plate's rate per plate area, shot down at its speed.
    fs.region = {{rb, rb, plate_z}, {c.length_m - rb, c.width_m - rb, plate_z}};
    fs.rate_per_s = f.fill_rate_per_s * area / (f.bin_length_m * f.bin_width_m);
    fs.velocity = {0, 0, -f.fill_velocity_m_per_s};
  } else {
    const double top = count * mean_particle_volume_m3(f) / (area * 0.25);
    fs.region = {{rb, rb, rb}, {c.length_m - rb, c.width_m - rb, std::max(top, 2 * rb)}};
    fs.attempts = 100;
  }
  ParticleFactory factory(fs);
  auto add_due = [&](double t) {
    const auto pos = s.sphere_positions();
    const auto rad = s.sphere_radii();
    for (const Placement& pl : factory.place_due(t, pos, rad)) add_particle(s, f, R, ids.soil, pl);
  };
  add_due(0);
  s.set_time_step(bed_time_step_s(f));
  auto run_s = [&](double seconds) {
    const long n = static_cast<long>(std::ceil(seconds / s.time_step_s()));
    s.run(n);
    out.sphere_steps += n * static_cast<long>(s.sphere_count());
  };
  if (f.fill_rate_per_s > 0) {
    // In batches, each once the last has cleared the plate (as the bin's fill).
    const double clear_s = f.fill_velocity_m_per_s > 0 ? 2 * rb / f.fill_velocity_m_per_s : 0.01;
    const double interval = std::clamp(clear_s, s.time_step_s(), 0.01);
    while (!factory.finished()) {
      run_s(interval);
      add_due(s.time_s());
    }
  }
  if (s.body_count() == 0) throw std::runtime_error("the factory placed no particle in the container");
  // Settled: until the mean kinetic energy per particle is under 1e-4 of its weight times a
  // diameter, at least 0.1 s and at most the preset's settle time.
  const double mass = total_mass_kg(s);
  const double unit = mass / static_cast<double>(s.body_count()) * 9.81 * 2 * rb;
  for (double t = 0; t < std::max(0.1, f.settle_time_s); t += 0.05) {
    run_s(0.05);
    if (t >= 0.1 && s.kinetic_energy_J() / static_cast<double>(s.body_count()) < 1e-4 * unit) break;
  }
  // Out of the container, or still flying far above the bed (a shot-in particle can bounce high; the
  // platen would start above it and spend seconds coming down).
  s.remove_bodies([&](const dem::BodyState& b) {
    return b.position.x() < 0 || b.position.x() > c.length_m || b.position.y() < 0 || b.position.y() > c.width_m ||
           b.position.z() < 0 || b.position.z() > 1.6 * c.sample_height_m;
  });
  out.platen = s.add_plane({{c.length_m / 2, c.width_m / 2, highest_top_m(s) + 0.1 * rb}, {0, 0, -1}}, out.wall, {},
                           "platen");
  const double M = total_mass_kg(s);
  PlatenGauge g{s, out.platen, area, out.sphere_steps, f};
  const double v = prep.platen_speed_m_per_s;
  const double max_time_s = 20.0 * c.sample_height_m / v;  // per loading: far more than any compression needs
  auto unload = [&] {
    // Up at the loading speed until the platen has touched nothing for 20 steps; the sample's
    // height is where it let go. Then a quarter of a particle higher, and still.
    double liftoff = plane_z_m(s, out.platen);
    int free_steps = 0;
    g.move(v);
    for (double t = 0; free_steps < 20; t += s.time_step_s()) {
      if (t > max_time_s) throw std::runtime_error("the platen did not lift off the sample");
      g.step();
      if (s.surface_load(out.platen).contacts == 0) {
        if (free_steps++ == 0) liftoff = plane_z_m(s, out.platen);
      } else {
        free_steps = 0;
      }
    }
    const double extra_s = 0.25 * rb / v;
    for (double t = 0; t < extra_s; t += s.time_step_s()) g.step();
    g.move(0);
    run_s(prep.rest_s);
    return liftoff;
  };

  {
    // One loading: down to a stress or to a bed density under the platen (whole sample), held,
    // unloaded; returns the height where the platen let go.
    auto cycle = [&](PlatenMode mode, double command) {
      // Loading, slowing down near the command so it is not overshot by the approach.
      for (double t = 0;; t += s.time_step_s()) {
        if (t > max_time_s) throw PreparationOutOfReach("the platen did not reach its target in " + key_number(t) + " s");
        double remaining = 0;
        if (mode == PlatenMode::bulk_density) {
          const double rho = M / (area * plane_z_m(s, out.platen));
          if (rho >= command) break;
          remaining = (command - rho) / command / 0.02;
        } else {
          if (g.stress_kPa >= command) break;
          remaining = (command - g.stress_kPa) / command / 0.2;
        }
        if (g.stress_kPa > prep.max_stress_kPa || s.max_overlap_ratio() > prep.max_overlap_ratio)
          throw PreparationOutOfReach("the platen bed is out of reach: at " + key_number(std::round(g.stress_kPa)) +
                                   " kPa (limit " + key_number(prep.max_stress_kPa) + ") overlaps reach " +
                                   key_number(std::round(100 * s.max_overlap_ratio())) + " % of a radius (limit " +
                                   key_number(100 * prep.max_overlap_ratio) + " %) short of " + to_string(prep) +
                                   " (solid fraction " + key_number(prep.target / f.particle_density_kg_per_m3) +
                                   " after unloading): " +
                                   (g.stress_kPa < 1 ? std::string("the particles are that far into each other before the platen bears "
                                                                   "(adhesive or plastic contacts)")
                                                     : std::string("the particles spring back (elastic contacts)")));
        g.move(-v * std::clamp(remaining, 0.05, 1.0));
        g.step();
        g.peak_kPa = std::max(g.peak_kPa, g.stress_kPa);
      }
      // Held: still (density) or servo-controlled at the stress (stress).
      g.move(0);
      for (double t = 0; t < prep.hold_s; t += s.time_step_s()) {
        if (mode == PlatenMode::stress)
          g.move(-v * std::clamp((command - g.stress_kPa) / command / 0.2, -1.0, 1.0));
        g.step();
        g.peak_kPa = std::max(g.peak_kPa, g.stress_kPa);
      }
      return unload();
    };
    // Every sample is first seated under the platen at a small stress, so that its height (where
    // the platen lets go) is measured as every other sample's; rained in only, that is all.
    out.cycles = 1;
    out.surface_z_m = cycle(PlatenMode::stress, prep.mode == PlatenMode::stress ? prep.target : prep.seating_kPa);
    if (prep.mode == PlatenMode::bulk_density) {
      // The platen sees the whole sample; the target is the core's. Their ratio, from the seated
      // bed, turns the target into the platen's command, and each cycle's miss corrects it.
      double rho = core_density(s, f, c, out.surface_z_m, 2 * rb);
      double command = prep.target * M / (area * out.surface_z_m) / rho;
      for (int k = 2; k <= prep.max_cycles; ++k) {
        const double miss = (rho - prep.target) / prep.target;
        out.target_met = std::abs(miss) <= prep.density_tolerance;
        if (out.target_met || miss > 0) break;  // met, or already denser (a platen cannot loosen a bed)
        out.cycles = k;
        out.surface_z_m = cycle(PlatenMode::bulk_density, command);
        rho = core_density(s, f, c, out.surface_z_m, 2 * rb);
        command *= prep.target / rho;
      }
      out.target_met = std::abs(rho - prep.target) <= prep.density_tolerance * prep.target;
    }
    out.preconsolidation_kPa = g.peak_kPa;
  }
  out.mould_bulk_density_kg_per_m3 = M / (area * out.surface_z_m);
  out.core_bulk_density_kg_per_m3 = core_density(s, f, c, out.surface_z_m, 2 * rb);
  out.bulk_density_kg_per_m3 = out.core_bulk_density_kg_per_m3;
  out.solid_fraction = out.bulk_density_kg_per_m3 / f.particle_density_kg_per_m3;
  out.particles = static_cast<long>(s.body_count());
  out.wall_s = seconds_since(t0);
  return out;
}

}  // namespace draftlab::scenario
