#include "draftlab/scenario/soil_bin.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/dem/io/vtk.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/soil.hpp"

namespace draftlab::scenario {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double max_scale(const Fidelity& f) { return f.size.kind == SizeKind::fixed ? f.size.scale : f.size.max_scale; }

double particle_volume_m3(const Fidelity& f) {
  const double R = f.particle_radius_m;
  return f.spheres_per_particle == 1 ? 4.0 / 3.0 * std::numbers::pi * R * R * R : thesis_clump(R, 1, 1818).volume_m3;
}

// Mean cube of the radius scale, by sampling (the log-normal is truncated).
double mean_scale_cubed(const Fidelity& f) {
  std::mt19937_64 rng(7);
  double s = 0;
  for (int i = 0; i < 20000; ++i) s += std::pow(draw_scale(f.size, rng), 3);
  return s / 20000;
}

// Steps for `seconds`, each step within the contacts' stable step and at most the preset's.
void run_for(dem::System& s, const Fidelity& f, double seconds, BedInfo& info, const Progress& progress,
             const std::string& stage) {
  const double t0 = s.time_s(), t_end = t0 + seconds;
  double reported = 0;
  while (s.time_s() < t_end - 0.5 * s.time_step_s()) {
    info.steps.step(s, f);
    info.sphere_steps += static_cast<long>(s.sphere_count());
    const double done = (s.time_s() - t0) / seconds;
    if (progress && done >= reported + 0.05) progress(stage, std::min(1.0, done)), reported = done;
  }
}

double core_bulk_density(const dem::System& s, const Fidelity& f, double surface_z) {
  const double W = simulated_width_m(f);
  const double x0 = 0.25 * f.bin_length_m, x1 = 0.75 * f.bin_length_m, y0 = 0.25 * W, y1 = 0.75 * W, z0 = 0.1 * surface_z, z1 = surface_z - 2 * f.particle_radius_m * max_scale(f);
  double mass = 0;
  for (const dem::BodyState& b : s.bodies())
    if (b.position.x() >= x0 && b.position.x() < x1 && b.position.y() >= y0 && b.position.y() < y1 &&
        b.position.z() >= z0 && b.position.z() < z1)
      mass += b.mass_kg;
  return mass / ((x1 - x0) * (y1 - y0) * (z1 - z0));
}

// Each particle's own bounding radius, from its mass (the radius scale goes as its cube root).
double own_radius_m(const Fidelity& f, const dem::BodyState& b) {
  const double unit_mass_kg = particle_volume_m3(f) * f.particle_density_kg_per_m3;
  return bounding_radius_m(f, f.particle_radius_m) * std::cbrt(b.mass_kg / unit_mass_kg);
}

// A tine put into the bin: its mesh in the bin's frame, the part of each triangle, and the test for a
// particle it overlaps.
struct PlacedTine {
  dem::TriangleMesh mesh;
  std::vector<int> part_of;  // per triangle, into part_names
  std::vector<std::string> part_names;
  std::function<bool(const dem::BodyState&)> overlaps;
  double rear_reach_m = 0;
};

// The tine's surface in its own frame: the parametric one, or the STL split into parts.
Triangles tine_surface(const Fidelity& f, const Treatment& t, const std::optional<dem::TriangleMesh>& stl,
                       double depth_m) {
  if (stl) return stl_tine_parts(*stl, depth_m, f.symmetric_half);
  return make_tine(tine_for(t, f));  // make_tine checks rake_deg
}

PlacedTine place_tine(const Fidelity& f, const Treatment& t, const std::optional<dem::TriangleMesh>& stl,
                      double lead_x_m, double tip_z_m, double depth_m) {
  const Triangles surface = tine_surface(f, t, stl, depth_m);
  PlacedTine placed{to_mesh(surface), {}, {}, {}, rear_reach_in_soil_m(surface, depth_m)};
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const std::string name = i < surface.part.size() && !surface.part[i].empty() ? surface.part[i] : "tine";
    const auto it = std::find(placed.part_names.begin(), placed.part_names.end(), name);
    placed.part_of.push_back(static_cast<int>(it - placed.part_names.begin()));
    if (it == placed.part_names.end()) placed.part_names.push_back(name);
  }
  double min_z = 1e300, max_x = -1e300;
  for (const auto& v : placed.mesh.vertices) min_z = std::min(min_z, v.z()), max_x = std::max(max_x, v.x());
  // The lowest point at the tip's height, the leading point at lead_x_m, the mid-plane on the bin's
  // (the symmetry wall y = 0 for the half).
  const dem::Vec3 shift(lead_x_m - max_x, f.symmetric_half ? 0.0 : f.bin_width_m / 2, tip_z_m - min_z);
  placed.mesh.translate(shift);
  if (stl) {
    placed.overlaps = [&f, mesh = placed.mesh](const dem::BodyState& b) {
      const double r = own_radius_m(f, b);
      for (const auto& tri : mesh.triangles) {
        const auto cp = dem::closest_point_on_triangle(b.position, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                                       mesh.vertices[tri[2]]);
        if ((cp.point - b.position).norm() < r) return true;
      }
      return false;
    };
  } else {
    placed.overlaps = [&f, g = tine_for(t, f), shift](const dem::BodyState& b) {
      return tine_distance_m(g, b.position - shift) < own_radius_m(f, b);
    };
  }
  return placed;
}

// Which triangles look forward (+1) or backward (-1) along the travel, for the face split.
std::vector<int> facing_of(const dem::TriangleMesh& mesh) {
  std::vector<int> facing;
  for (const auto& tri : mesh.triangles) {
    const dem::Vec3 n =
        (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    facing.push_back(n.x() > 1e-9 * n.norm() ? 1 : (n.x() < -1e-9 * n.norm() ? -1 : 0));
  }
  return facing;
}

// The draft over the samples whose travel lies in [from_m, to_m] (all samples when none is given).
MeasuredStretch measure_stretch(const ForceSeries& s, std::optional<std::pair<double, double>> range) {
  MeasuredStretch m;
  std::vector<double> draft;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < s.t_s.size(); ++i)
    if (!range || (s.travel_m[i] >= range->first && s.travel_m[i] <= range->second)) at.push_back(i);
  if (range) m.from_m = range->first, m.to_m = range->second;
  m.samples = at.size();
  m.part_mean_N.assign(s.part_names.size(), 0.0);
  if (at.empty()) return m;
  for (std::size_t i : at) draft.push_back(s.draft_N[i]);
  m.t_begin_s = s.t_s[at.front()];
  m.t_end_s = s.t_s[at.back()];
  const double n = static_cast<double>(at.size());
  for (std::size_t i : at) {
    m.vertical_N += s.vertical_N[i] / n;
    m.lateral_N += s.lateral_N[i] / n;
    for (std::size_t k = 0; k < s.part_names.size(); ++k) m.part_mean_N[k] += s.part_draft_N[k][i] / n;
  }
  if (draft.size() >= 20) {
    const MeanInterval ci = batch_means_interval(draft, 10, 0.95);
    m.mean_N = ci.mean, m.ci_low_N = ci.low, m.ci_high_N = ci.high, m.std_error_N = ci.std_error;
  } else {
    for (double d : draft) m.mean_N += d / n;
    m.ci_low_N = m.ci_high_N = m.mean_N;
  }
  const std::size_t third = draft.size() / 3;
  if (third > 0 && m.mean_N != 0) {
    double first = 0, last = 0;
    for (std::size_t i = 0; i < third; ++i) first += draft[i], last += draft[draft.size() - 1 - i];
    m.drift_fraction = (last - first) / static_cast<double>(third) / m.mean_N;
  }
  return m;
}

// Steps the system for duration_s and records the forces on the tine every
// force_sample_interval_s (the mean over the interval, not the last step's value, so the series
// is not aliased), scaled to the whole tine (twice the half's with the symmetric half); then the
// draft over the measuring stretch, the steady window of the draft and the means over it.
void record_forces(dem::System& s, int tine, const PlacedTine& placed, const Fidelity& f, double duration_s,
                   double speed_m_per_s, std::optional<std::pair<double, double>> stretch,
                   const std::optional<std::filesystem::path>& vtk_dir, const SteadyStateOptions& steady,
                   const Progress& progress, TineRun& run) {
  const std::vector<int> facing = facing_of(*s.mesh(tine));
  const double whole = f.symmetric_half ? 2.0 : 1.0;
  std::optional<dem::io::FrameWriter> frames;
  if (vtk_dir) frames.emplace(*vtk_dir);
  constexpr double kFrameInterval_s = 0.02;
  const double t_start = s.time_s(), t_end = t_start + duration_s;
  const std::size_t parts = placed.part_names.size();
  run.forces.part_names = placed.part_names;
  run.forces.part_draft_N.assign(parts, {});
  // Each sample is the time-weighted mean over its interval: the step changes under keep_step_stable.
  dem::Vec3 sum = dem::Vec3::Zero();
  double front_fx = 0, back_fx = 0, in_sample_s = 0, next_frame_s = kFrameInterval_s;
  std::vector<double> part_fx(parts, 0.0);
  while (s.time_s() < t_end - 0.5 * s.time_step_s()) {
    run.steps.step(s, f);
    const double w = s.time_step_s();  // the step just taken
    const dem::SurfaceLoad& load = s.surface_load(tine);
    sum += w * load.force;
    for (std::size_t i = 0; i < load.triangle_force.size() && i < facing.size(); ++i) {
      const double fx = w * load.triangle_force[i].x();
      if (facing[i] > 0) front_fx += fx;
      if (facing[i] < 0) back_fx += fx;
      part_fx[static_cast<std::size_t>(placed.part_of[i])] += fx;
    }
    in_sample_s += w;
    run.max_overlap_ratio = std::max(run.max_overlap_ratio, s.max_overlap_ratio());
    if (in_sample_s >= f.force_sample_interval_s - 0.5 * w) {
      const double n = in_sample_s;
      run.forces.t_s.push_back(s.time_s() - t_start);
      run.forces.travel_m.push_back(speed_m_per_s * (s.time_s() - t_start));
      run.forces.draft_N.push_back(-whole * sum.x() / n);
      run.forces.lateral_N.push_back(sum.y() / n);
      run.forces.vertical_N.push_back(whole * sum.z() / n);
      run.forces.draft_front_N.push_back(-whole * front_fx / n);
      run.forces.draft_back_N.push_back(-whole * back_fx / n);
      for (std::size_t p = 0; p < parts; ++p) run.forces.part_draft_N[p].push_back(-whole * part_fx[p] / n);
      sum.setZero();
      front_fx = back_fx = in_sample_s = 0;
      std::fill(part_fx.begin(), part_fx.end(), 0.0);
      if (progress && run.forces.t_s.size() % 10 == 0) progress("tine", (s.time_s() - t_start) / duration_s);
    }
    if (frames && s.time_s() - t_start >= next_frame_s - 0.5 * w) frames->write(s), next_frame_s += kFrameInterval_s;
  }
  run.sphere_steps = run.steps.steps * static_cast<long>(s.sphere_count());
  run.contacts_at_end = s.surface_load(tine).contacts;
  run.stretch = measure_stretch(run.forces, stretch);
  run.steady = find_steady_window(run.forces.t_s, run.forces.draft_N, steady);
  std::size_t b = 0, e = run.forces.t_s.size();
  if (run.steady.window) b = run.steady.window->begin, e = run.steady.window->end;
  for (std::size_t i = b; i < e; ++i) {
    run.mean_vertical_N += run.forces.vertical_N[i] / static_cast<double>(e - b);
    run.mean_lateral_N += run.forces.lateral_N[i] / static_cast<double>(e - b);
  }
}

// A bed being made, saved in two alternating checkpoints (STEM.0.dlckpt, STEM.1.dlckpt) and a state
// file written after its checkpoint (STEM.state, naming it), so a kill at any moment leaves the
// last complete pair; the checkpoint's time and body count are checked against the state.
struct SavedBed {
  std::string stage;  // "fill" (at a batch boundary) or "settled" (before the skim)
  int generation = 0;
  double time_s = 0;
  long bodies = 0;
  long sphere_steps = 0;
  double wall_s = 0;
  FactoryState factory;
  StepLog steps;
};

std::filesystem::path saved_checkpoint(const std::filesystem::path& stem, int generation) {
  return stem.string() + "." + std::to_string(generation) + ".dlckpt";
}

std::filesystem::path saved_state(const std::filesystem::path& stem) { return stem.string() + ".state"; }

void write_saved_bed(const std::filesystem::path& stem, const dem::System& s, const SavedBed& b) {
  s.write_checkpoint(saved_checkpoint(stem, b.generation));
  std::ostringstream out;
  out.precision(17);
  out << "draftlab-bed-progress/2\nstage=" << b.stage << "\ngeneration=" << b.generation << "\ntime_s=" << b.time_s
      << "\nbodies=" << b.bodies << "\nsphere_steps=" << b.sphere_steps << "\nwall_s=" << b.wall_s
      << "\nfactory_created=" << b.factory.created << "\nfactory_failed=" << b.factory.failed
      << "\nfactory_rng=" << b.factory.rng << "\nsteps=" << b.steps.steps << "\nmin_step_s=" << b.steps.min_step_s
      << "\nmax_stability_ratio=" << b.steps.max_stability_ratio << "\n";
  write_file_replacing(saved_state(stem), out.str());
}

// The saved bed when a complete, consistent one is there; otherwise none (the bed is made anew: a
// save is a cache of work, never the only copy of anything).
std::optional<std::pair<SavedBed, dem::System>> read_saved_bed(const std::filesystem::path& stem) {
  std::ifstream in(saved_state(stem));
  std::string line;
  if (!in || !std::getline(in, line) || line != "draftlab-bed-progress/2") return std::nullopt;
  std::map<std::string, std::string> v;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) return std::nullopt;
    v[line.substr(0, eq)] = line.substr(eq + 1);
  }
  try {
    SavedBed b;
    b.stage = v.at("stage");
    b.generation = std::stoi(v.at("generation"));
    b.time_s = std::stod(v.at("time_s"));
    b.bodies = std::stol(v.at("bodies"));
    b.sphere_steps = std::stol(v.at("sphere_steps"));
    b.wall_s = std::stod(v.at("wall_s"));
    b.factory = {v.at("factory_rng"), std::stol(v.at("factory_created")), std::stol(v.at("factory_failed"))};
    b.steps = {std::stol(v.at("steps")), std::stod(v.at("min_step_s")), std::stod(v.at("max_stability_ratio"))};
    if ((b.stage != "fill" && b.stage != "settled") || (b.generation != 0 && b.generation != 1)) return std::nullopt;
    dem::System s = dem::System::read_checkpoint(saved_checkpoint(stem, b.generation));
    if (s.time_s() != b.time_s || static_cast<long>(s.body_count()) != b.bodies) return std::nullopt;
    return std::make_pair(std::move(b), std::move(s));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The bin: a floor of steel (the soil-steel interaction, so the bed does not slide on it) and the
// four walls, of steel or, with frictionless walls, of a "wall" material whose interaction with the
// soil has no friction, rolling resistance or adhesion (restitution as the soil's).
void add_bin_walls(dem::System& s, const Fidelity& f, const ContactParameters& p, int steel) {
  int wall = steel;
  if (f.frictionless_walls) {
    wall = s.add_material({"wall", steel_material().shear_modulus_Pa, steel_material().poisson_ratio,
                           steel_material().density_kg_per_m3});
    dem::Interaction smooth;
    smooth.restitution = p.restitution;
    smooth.static_friction = 0;
    smooth.rolling_friction = 0;
    smooth.cohesion = dem::Cohesion::none;
    for (int other = 0; other < wall; ++other) s.set_interaction(other, wall, smooth);
    s.set_interaction(wall, wall, smooth);
  }
  const double L = f.bin_length_m, W = simulated_width_m(f);
  s.add_plane({{0, 0, 0}, {0, 0, 1}}, steel, {}, "floor");
  s.add_plane({{0, 0, 0}, {1, 0, 0}}, wall, {}, "wall_lead");
  s.add_plane({{L, 0, 0}, {-1, 0, 0}}, wall, {}, "wall_far");
  s.add_plane({{0, 0, 0}, {0, 1, 0}}, wall, {}, f.symmetric_half ? "symmetry" : "wall_side_0");
  s.add_plane({{0, W, 0}, {0, -1, 0}}, wall, {}, "wall_side_1");
}

// The bed; with a standing tine, the tine is in the bin from the start and the soil is filled,
// settled, skimmed and relaxed around it (the particles the loose fill put where it stands go).
Bed make_bed_around(const Fidelity& f, const ContactParameters& p, int threads, const Progress& progress,
                    const PlacedTine* standing, int* standing_id, const std::optional<BedSaves>& saves = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = f.particle_radius_m;
  SoilIds ids;
  Bed bed{make_soil_system(p, f, R, ids, threads), {}, ids.soil, ids.steel, -1, p};
  dem::System& s = bed.system;
  const double W = simulated_width_m(f);
  add_bin_walls(s, f, p, ids.steel);
  if (standing) *standing_id = s.add_mesh(standing->mesh, ids.steel, {}, "tine");

  const double rb = bounding_radius_m(f, R) * max_scale(f);
  const double plan = f.bin_length_m * W;
  const long count = planned_bed_particles(f);
  FactorySpec fs;
  fs.count = count;
  fs.size = f.size;
  fs.bounding_radius_m = bounding_radius_m(f, R);
  fs.seed = 20250101 + 7919 * static_cast<std::uint64_t>(f.bed_seed);
  if (f.fill_rate_per_s > 0) {
    // Thesis: a plate on top of the bin, particles at a rate with a downward velocity.
    fs.region = {{rb, rb, f.bin_height_m - rb}, {f.bin_length_m - rb, W - rb, f.bin_height_m - rb}};
    fs.rate_per_s = f.fill_rate_per_s;
    fs.velocity = {0, 0, -f.fill_velocity_m_per_s};
  } else {
    // All at once in a column over the bin (its walls are planes, so they hold the column),
    // loose enough for random placement to find room (solid fraction ~0.25).
    const double top = count * mean_particle_volume_m3(f) / (plan * 0.25);
    fs.region = {{rb, rb, rb}, {f.bin_length_m - rb, W - rb, std::max(top, f.bin_height_m)}};
    fs.attempts = 100;
  }
  ParticleFactory factory(fs);
  auto add_due = [&](double t) {
    const auto pos = s.sphere_positions();
    const auto rad = s.sphere_radii();
    for (const Placement& pl : factory.place_due(t, pos, rad)) add_particle(s, f, R, ids.soil, pl);
    if (standing) s.remove_bodies(standing->overlaps);
  };
  // What a save holds besides the system; `wall_before` is the making's wall time before a resume.
  SavedBed saved;
  double wall_before = 0;
  auto last_save = std::chrono::steady_clock::now();
  auto save = [&](const std::string& stage) {
    saved = {stage, 1 - saved.generation, s.time_s(), static_cast<long>(s.body_count()), bed.info.sphere_steps,
             wall_before + seconds_since(t0), factory.state(), bed.info.steps};
    write_saved_bed(saves->stem, s, saved);
    last_save = std::chrono::steady_clock::now();
  };
  std::optional<std::pair<SavedBed, dem::System>> resumed;
  if (saves) resumed = read_saved_bed(saves->stem);
  if (resumed) {
    try {
      factory.restore(resumed->first.factory);
    } catch (const std::invalid_argument&) {
      resumed.reset();  // a random stream that does not parse: a damaged save, ignored like any other
    }
  }
  if (resumed) {
    saved = resumed->first;
    s = std::move(resumed->second);
    s.set_threads(threads);
    bed.info.sphere_steps = saved.sphere_steps;
    bed.info.steps = saved.steps;
    wall_before = saved.wall_s;
    if (progress) progress("resume", static_cast<double>(factory.created() + factory.failed()) / count);
  } else {
    add_due(0);
    s.set_time_step(bed_time_step_s(f));
  }
  const bool settled = resumed && saved.stage == "settled";
  if (f.fill_rate_per_s > 0 && !settled) {
    // EDEM makes a factory's particles step by step; here they come in batches, each made once
    // the last one has cleared the plate (a particle diameter at the fill velocity), so a batch
    // never finds the plate taken by the one before and fails its placements for that reason.
    const double clear_s = f.fill_velocity_m_per_s > 0 ? 2 * rb / f.fill_velocity_m_per_s : 0.01;
    const double interval = std::clamp(clear_s, s.time_step_s(), 0.01);
    while (!factory.finished()) {
      run_for(s, f, interval, bed.info, {}, "fill");
      add_due(s.time_s());
      if (saves && seconds_since(last_save) >= saves->every_s) save("fill");
      if (progress) progress("fill", static_cast<double>(factory.created() + factory.failed()) / count);
    }
  }
  if (!settled) {
    run_for(s, f, f.settle_time_s, bed.info, progress, "settle");
    if (saves) save("settled");
  }
  const double top = bed_top_m(s, f);
  if (top < f.bed_height_m)
    throw std::runtime_error("the bed settled to " + std::to_string(top) + " m, below the preset's bed height " +
                             std::to_string(f.bed_height_m) + " m (" + std::to_string(s.body_count()) + " particles in the bin, " +
                             std::to_string(count) + " planned, " + std::to_string(factory.failed()) + " not placed)");
  s.remove_bodies([&](const dem::BodyState& b) { return b.position.z() > f.bed_height_m; });
  run_for(s, f, f.relax_time_s, bed.info, progress, "relax");
  bed.info.surface_z_m = bed_top_m(s, f);
  bed.info.bulk_density_kg_per_m3 = core_bulk_density(s, f, bed.info.surface_z_m);
  bed.info.particles = static_cast<long>(s.body_count());
  bed.info.spheres = static_cast<long>(s.sphere_count());
  bed.info.factory_failed = factory.failed();
  bed.info.wall_s = wall_before + seconds_since(t0);
  return bed;
}

}  // namespace

double bed_top_m(const dem::System& s, const Fidelity& f) {
  std::vector<double> tops;
  const auto pos = s.sphere_positions();
  const auto rad = s.sphere_radii();
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].x() > 0.2 * f.bin_length_m && pos[i].x() < 0.8 * f.bin_length_m &&
        pos[i].y() > 0.2 * simulated_width_m(f) && pos[i].y() < 0.8 * simulated_width_m(f))
      tops.push_back(pos[i].z() + rad[i]);
  if (tops.empty()) return 0;
  std::sort(tops.begin(), tops.end());
  return tops[static_cast<std::size_t>(0.9 * static_cast<double>(tops.size() - 1))];
}

namespace {

Fidelity without_layer(Fidelity f) {
  f.layer_depth_m = 0;
  f.layer_surface_energy_ratio = 1;
  return f;
}

// The layer put into a made bed: the particles whose centres lie deeper than layer_depth_m below
// its surface take the layer's soil, then the bed relaxes again so the new bonds settle.
Bed with_layer(Bed bed, const Fidelity& f, const Progress& progress) {
  if (!(f.layer_depth_m > 0)) return bed;
  bed.layer = add_layer_soil(bed.system, bed.contact, f, f.particle_radius_m, {bed.soil, bed.steel});
  const double below_z = bed.info.surface_z_m - f.layer_depth_m;
  bed.system.set_material([&](const dem::BodyState& b) { return b.position.z() < below_z; }, bed.layer);
  run_for(bed.system, f, f.relax_time_s, bed.info, progress, "relax");
  bed.info.surface_z_m = bed_top_m(bed.system, f);
  bed.info.bulk_density_kg_per_m3 = core_bulk_density(bed.system, f, bed.info.surface_z_m);
  return bed;
}

}  // namespace

Bed make_bed(const Fidelity& f, const ContactParameters& p, int threads, const Progress& progress,
             const std::optional<BedSaves>& saves) {
  return with_layer(make_bed_around(without_layer(f), p, threads, progress, nullptr, nullptr, saves), f, progress);
}

void remove_saved_bed(const std::filesystem::path& stem) {
  std::error_code ignored;
  std::filesystem::remove(saved_state(stem), ignored);
  for (int g : {0, 1}) std::filesystem::remove(saved_checkpoint(stem, g), ignored);
}

Bed bed_from_cache(const std::filesystem::path& dir, const Fidelity& f, const ContactParameters& p, int threads,
                   const Progress& progress, double save_every_s) {
  const std::string key = cache_key({{"bed", describe_bed(f)}, {"contact", contact_text(p)}, {"version", "bed/4"},
                                     {"model_source", model_source_id()}});
  const std::filesystem::path ckpt = dir / ("bed_" + fnv1a_hex(key) + ".dlckpt");
  PredictionCache info_cache(dir);
  // One maker per bed: another process on this cache (an MPI rank) waits here, then reads it.
  std::filesystem::create_directories(dir);
  const FileLock maker = FileLock::wait(dir / ("bed_" + fnv1a_hex(key) + ".lock"));
  if (const auto info = info_cache.find(key); info && std::filesystem::exists(ckpt)) {
    Bed bed{dem::System::read_checkpoint(ckpt), {}, static_cast<int>(info->at("soil")),
            static_cast<int>(info->at("steel")), info->count("layer") ? static_cast<int>(info->at("layer")) : -1, p};
    bed.system.set_threads(threads);
    bed.info.surface_z_m = info->at("surface_z_m");
    bed.info.bulk_density_kg_per_m3 = info->at("bulk_density_kg_per_m3");
    bed.info.particles = static_cast<long>(info->at("particles"));
    bed.info.spheres = static_cast<long>(info->at("spheres"));
    bed.info.factory_failed = static_cast<long>(info->at("factory_failed"));
    bed.info.steps = {static_cast<long>(info->at("steps")), info->at("min_step_s"), info->at("max_stability_ratio")};
    return bed;
  }
  // A bed of the `thesis` preset fills for tens of hours: saved as it goes, a killed run resumes.
  // A layered bed is the soil's own bed (cached under its own key) with the layer put in.
  const std::filesystem::path stem = dir / ("bed_" + fnv1a_hex(key) + ".partial");
  Bed bed = f.layer_depth_m > 0
                ? with_layer(bed_from_cache(dir, without_layer(f), p, threads, progress, save_every_s), f, progress)
                : make_bed(f, p, threads, progress, BedSaves{stem, save_every_s});
  bed.system.write_checkpoint(ckpt);  // written whole or not at all
  std::map<std::string, double> info = {{"soil", bed.soil},
                         {"steel", bed.steel},
                         {"surface_z_m", bed.info.surface_z_m},
                         {"bulk_density_kg_per_m3", bed.info.bulk_density_kg_per_m3},
                         {"particles", static_cast<double>(bed.info.particles)},
                         {"spheres", static_cast<double>(bed.info.spheres)},
                         {"factory_failed", static_cast<double>(bed.info.factory_failed)},
                         {"wall_s", bed.info.wall_s},
                         {"sphere_steps", static_cast<double>(bed.info.sphere_steps)},
                         {"steps", static_cast<double>(bed.info.steps.steps)},
                         {"min_step_s", bed.info.steps.min_step_s},
                         {"max_stability_ratio", bed.info.steps.max_stability_ratio}};
  if (bed.layer >= 0) info["layer"] = bed.layer;
  info_cache.store(key, info);
  remove_saved_bed(stem);
  return bed;
}

dem::TriangleMesh to_mesh(const Triangles& t) {
  dem::TriangleMesh m;
  m.vertices = t.vertices;
  m.triangles = t.triangles;
  return m;
}

TineGeometry tine_for(const Treatment& t, const Fidelity& f) {
  TineGeometry g = thesis_tine(t.rake_deg, units::cm_to_m(t.width_cm), f.tine_blade_height_m, f.tine_shank_height_m,
                               f.tine_thickness_m);
  g.half = f.symmetric_half;
  return g;
}

namespace {

// The part of each triangle on the side n . x >= c (Sutherland-Hodgman, fanned back into triangles),
// with `part` (when given) as the kept pieces' part name.
void clip_into(const Triangles& t, const Eigen::Vector3d& n, double c, const std::string* part, Triangles& out) {
  for (std::size_t i = 0; i < t.triangles.size(); ++i) {
    std::vector<Eigen::Vector3d> poly;
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = t.vertices[static_cast<std::size_t>(t.triangles[i][k])];
      const Eigen::Vector3d& b = t.vertices[static_cast<std::size_t>(t.triangles[i][(k + 1) % 3])];
      const double da = n.dot(a) - c, db = n.dot(b) - c;
      if (da >= 0) poly.push_back(a);
      if ((da >= 0) != (db >= 0)) {
        const Eigen::Vector3d x = a + (b - a) * (da / (da - db));
        poly.push_back(x - n * (n.dot(x) - c));  // onto the plane, so no rounding leaves it outside
      }
    }
    if (poly.size() < 3) continue;
    const int base = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), poly.begin(), poly.end());
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      if ((poly[k] - poly[0]).cross(poly[k + 1] - poly[0]).norm() < 1e-18) continue;  // a sliver on the plane
      out.triangles.push_back({base, base + static_cast<int>(k), base + static_cast<int>(k) + 1});
      out.part.push_back(part ? *part : (i < t.part.size() ? t.part[i] : std::string()));
    }
  }
}

}  // namespace

Triangles cut_at_mid_plane(const Triangles& t) {
  Triangles out;
  clip_into(t, Eigen::Vector3d(0, 1, 0), 0.0, nullptr, out);
  return out;
}

Triangles stl_tine_parts(const dem::TriangleMesh& stl, double depth_m, bool half) {
  const Triangles t{stl.vertices, stl.triangles, {}};
  double min_z = 1e300;
  for (const auto& v : t.vertices) min_z = std::min(min_z, v.z());
  // Split at the soil's surface: below it the blade, above it the shank.
  Triangles parts;
  const std::string blade = "blade", shank = "shank";
  clip_into(t, Eigen::Vector3d(0, 0, -1), -(min_z + depth_m), &blade, parts);
  clip_into(t, Eigen::Vector3d(0, 0, 1), min_z + depth_m, &shank, parts);
  return half ? cut_at_mid_plane(parts) : parts;
}

double rear_reach_in_soil_m(const Triangles& t, double depth_m) {
  double min_z = 1e300, max_x = -1e300;
  for (const auto& v : t.vertices) min_z = std::min(min_z, v.z()), max_x = std::max(max_x, v.x());
  const double level = min_z + depth_m;
  double rear = max_x;
  for (const auto& tri : t.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = t.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      const Eigen::Vector3d& b = t.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>((k + 1) % 3)])];
      if (a.z() <= level) rear = std::min(rear, a.x());
      if ((a.z() < level) != (b.z() < level)) rear = std::min(rear, a.x() + (b.x() - a.x()) * (level - a.z()) / (b.z() - a.z()));
    }
  return max_x - rear;
}

PassPlan pass_plan(const Fidelity& f, double depth_m, double rear_reach_m) {
  PassPlan p;
  p.lead_start_x_m = f.tine_start_x_m + (f.tine_start_whole_tool ? rear_reach_m : 0.0);
  p.lead_end_x_m = f.bin_length_m - stop_before_end_m(f, depth_m);
  p.travel_m = p.lead_end_x_m - p.lead_start_x_m;
  p.measure_from_m = f.measure_from_fraction * p.travel_m;
  p.measure_to_m = f.measure_to_fraction * p.travel_m;
  return p;
}

PassPlan treatment_pass_plan(const Fidelity& f, const Treatment& t, const std::optional<dem::TriangleMesh>& stl) {
  const double depth_m = units::cm_to_m(t.working_depth_cm());
  const double reach = rear_reach_in_soil_m(tine_surface(f, t, stl, depth_m), depth_m);
  const PassPlan plan = pass_plan(f, depth_m, reach);
  if (!(plan.travel_m > 0))
    throw InputError({.field = "depth_cm"}, "the " + f.name + " bin (" + std::to_string(f.bin_length_m) +
                                                " m long) is too short for this tine at " +
                                                std::to_string(t.working_depth_cm()) + " cm: it reaches " +
                                                std::to_string(reach) + " m back from its tip in the soil");
  return plan;
}

TineRun run_tine(Bed& bed, const Fidelity& f, const Treatment& t, const TineRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  dem::System& s = bed.system;
  const double depth_m = units::cm_to_m(t.working_depth_cm());
  const double R = f.particle_radius_m * max_scale(f);
  // A particle diameter of soil must stay under the tip, or the floor carries the tine.
  const double max_depth_m = bed.info.surface_z_m - 2 * R;
  if (!(depth_m > 0) || depth_m > max_depth_m)
    throw InputError({.field = "depth_cm"}, "depth " + std::to_string(t.working_depth_cm()) +
                                                " cm is beyond the bin: the " + f.name + " bed allows up to " +
                                                std::to_string(units::m_to_cm(max_depth_m)) + " cm");
  if (o.move && !(t.speed_kph > 0)) throw InputError({.field = "speed_kph"}, "the tine needs a speed > 0");
  const PassPlan plan = treatment_pass_plan(f, t, o.stl_tine);
  PlacedTine placed = place_tine(f, t, o.stl_tine, plan.lead_start_x_m, bed.info.surface_z_m - depth_m, depth_m);
  TineRun run;
  // The slot the tine is put into: the particles it would overlap go, and no more.
  const std::size_t before = s.body_count();
  s.remove_bodies(placed.overlaps);
  run.removed_for_slot = static_cast<long>(before - s.body_count());
  const double v = o.move ? units::kph_to_m_per_s(t.speed_kph) : 0.0;
  const int tine_material = add_tine_material(s, bed.contact, f, f.particle_radius_m, {bed.soil, bed.steel}, bed.layer);
  const int tine = s.add_mesh(placed.mesh, tine_material, {.velocity = dem::Vec3(v, 0, 0)}, "tine");
  std::optional<std::pair<double, double>> stretch;
  if (o.move) stretch = std::make_pair(plan.measure_from_m, plan.measure_to_m);
  record_forces(s, tine, placed, f, o.duration_s.value_or(o.move ? plan.travel_m / v : 0.2), v, stretch, o.vtk_dir,
                o.steady, o.progress, run);
  run.wall_s = seconds_since(t0);
  return run;
}

StandingTineRun stand_tine_in_bed(const Fidelity& f, const ContactParameters& p, const Treatment& t,
                                  double surface_z_m, double duration_s, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const double depth_m = units::cm_to_m(t.working_depth_cm());
  // In the bin's middle, away from its end walls.
  const double reach = rear_reach_in_soil_m(make_tine(tine_for(t, f)), depth_m);
  const PlacedTine placed = place_tine(f, t, std::nullopt, f.bin_length_m / 2 + reach / 2, surface_z_m - depth_m, depth_m);
  double tip_z = 1e300;
  for (const auto& v : placed.mesh.vertices) tip_z = std::min(tip_z, v.z());
  int tine = -1;
  StandingTineRun out;
  Bed bed = make_bed_around(f, p, threads, {}, &placed, &tine);
  out.bed = bed.info;
  out.depth_cm = units::m_to_cm(bed.info.surface_z_m - tip_z);
  record_forces(bed.system, tine, placed, f, duration_s, 0.0, std::nullopt, std::nullopt, {}, {}, out.run);
  out.run.wall_s = seconds_since(t0);
  return out;
}

double stop_before_end_m(const Fidelity& f, double depth_m) {
  return f.tine_stop_before_end_m + f.tine_stop_per_depth * depth_m;
}

double pass_length_m(const Fidelity& f, double depth_m, double rear_reach_m) {
  return pass_plan(f, depth_m, rear_reach_m).travel_m;
}

double mean_particle_volume_m3(const Fidelity& f) { return particle_volume_m3(f) * mean_scale_cubed(f); }

long planned_bed_particles(const Fidelity& f) {
  return static_cast<long>(f.bin_length_m * f.bin_width_m * f.bed_height_m * f.fill_solid_fraction * 1.08 /
                           mean_particle_volume_m3(f));
}

}  // namespace draftlab::scenario
