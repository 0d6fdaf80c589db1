#pragma once
// The soil bin (thesis 5.4: the 400 x 200 x 500 mm "virtual box") and the tine drawn through
// it. A bed is filled from the particle factory, settled, skimmed flat at the preset's bed
// height and relaxed; its bulk density is measured in a core away from the walls. It is
// checkpointed once and read back for every treatment, so each run starts from the same bed.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/treatment.hpp"
#include "draftlab/dem/geometry/mesh.hpp"
#include "draftlab/dem/system.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/steady_state.hpp"
#include "draftlab/scenario/tine.hpp"

namespace draftlab::scenario {

using Progress = std::function<void(const std::string& stage, double done_fraction)>;

struct BedInfo {
  double surface_z_m = 0;            // the skimmed surface
  double bulk_density_kg_per_m3 = 0; // in the core x 25-75 %, y 25-75 %, z 10 % .. surface - 2 R
  long particles = 0;
  long spheres = 0;
  long factory_failed = 0;           // particles the factory could not place
  double wall_s = 0;                 // to make it (0 when read from the checkpoint)
  long sphere_steps = 0;
  StepLog steps;                     // the making's steps (keep_step_stable), also from the cache
};

struct Bed {
  dem::System system;
  BedInfo info;
  int soil = -1, steel = -1;
  int layer = -1;             // the layered bed's lower soil (Fidelity::layer_depth_m > 0)
  ContactParameters contact;  // the soil's, for the tine's material (Fidelity::tool_surface_energy_J_per_m2)
};

// The bed's surface: the 90th percentile of sphere tops in the bin's central part (away from the
// walls, where a heap's edge would bias it).
double bed_top_m(const dem::System& s, const Fidelity& f);

// Mean volume of one of the preset's particles: the unscaled particle's times the radius scale's
// mean cube (by sampling: the log-normal is truncated).
double mean_particle_volume_m3(const Fidelity& f);

// The particles make_bed plans for the preset's bed: enough to settle above the bed height at
// Fidelity::fill_solid_fraction, with 8 % spare to skim.
long planned_bed_particles(const Fidelity& f);

// Where a bed being made is saved, so that a killed run resumes: STEM.state and two alternating
// checkpoints STEM.0.dlckpt / STEM.1.dlckpt, written at the first fill batch after every `every_s`
// seconds of wall time and once the bed has settled (before the skim). A save that is missing,
// incomplete or inconsistent is ignored and the bed made anew. A resumed bed is the bed the
// uninterrupted run makes (the engine restarts bitwise; the factory's random stream is saved).
struct BedSaves {
  std::filesystem::path stem;
  double every_s = 600;
};

// Fills, settles, skims and relaxes a bed (no cache); with `saves`, resumes from a save there.
Bed make_bed(const Fidelity& f, const ContactParameters& p, int threads = 0, const Progress& progress = {},
             const std::optional<BedSaves>& saves = {});
// Removes a bed's saves (once the finished bed is stored).
void remove_saved_bed(const std::filesystem::path& stem);

// The bed from `dir` when its checkpoint is there (same fidelity and parameters: the name is a
// hash of both), otherwise made and written there; while it is made it is saved every
// `save_every_s` of wall time (BedSaves, stem dir/bed_HASH.partial) and resumed from there.
Bed bed_from_cache(const std::filesystem::path& dir, const Fidelity& f, const ContactParameters& p, int threads = 0,
                   const Progress& progress = {}, double save_every_s = 600);

// The tine: from the parametric geometry, or any STL in the tine's frame (tip at the origin,
// travel +x, z up, mid-plane y = 0).
dem::TriangleMesh to_mesh(const Triangles& t);
// The parametric tine of a treatment (thesis_tine): width and rake from the treatment, the
// preset's thickness, blade height and shank; cut at its mid-plane for the symmetric half.
TineGeometry tine_for(const Treatment& t, const Fidelity& f);

// A tine read from STL with its parts: the triangles whose centre lies more than `depth_m` above the
// mesh's lowest point are the "shank" (above the soil's surface), the others the "blade". With
// `half`, the surface is cut at its mid-plane y = 0 and the half y >= 0 kept (the cut face is not
// closed: it lies on the symmetry wall, where no particle reaches).
Triangles stl_tine_parts(const dem::TriangleMesh& stl, double depth_m, bool half);
// The part y >= 0 of a surface, triangles crossing y = 0 clipped there.
Triangles cut_at_mid_plane(const Triangles& t);

// How far back from its leading point a tine reaches at the soil's surface: the rearmost point of
// the surface at most depth_m above its lowest point (vertices and edge crossings of that height).
double rear_reach_in_soil_m(const Triangles& t, double depth_m);

// The pass of a tine at a depth: where its leading point starts and stops (x in the bin), the
// travel, and the fixed stretch of the travel the draft is measured over (Fidelity::measure_*).
struct PassPlan {
  double lead_start_x_m = 0;
  double lead_end_x_m = 0;
  double travel_m = 0;
  double measure_from_m = 0;  // of travel from the start
  double measure_to_m = 0;
};
// rear_reach_m: rear_reach_in_soil_m of the tine (used when Fidelity::tine_start_whole_tool).
PassPlan pass_plan(const Fidelity& f, double depth_m, double rear_reach_m);
// The pass of a treatment's tine (the parametric one, or the STL), checked before any simulation:
// InputError (field depth_cm) when the bin leaves the tine no travel.
PassPlan treatment_pass_plan(const Fidelity& f, const Treatment& t, const std::optional<dem::TriangleMesh>& stl);

struct TineRunOptions {
  bool move = true;                                    // false: the tine stands in the bed
  std::optional<double> duration_s;                    // default: travel to the end of the bin
  std::optional<std::filesystem::path> vtk_dir;
  std::optional<dem::TriangleMesh> stl_tine;            // replaces the parametric tine
  SteadyStateOptions steady;
  int threads = 0;
  Progress progress;
};

struct ForceSeries {
  std::vector<double> t_s;
  std::vector<double> draft_N;    // horizontal, against the travel (-Fx of the soil on the tine)
  std::vector<double> vertical_N; // Fz
  std::vector<double> lateral_N;  // Fy
  // The draft split by the faces that carry it: triangles whose outward normal looks forward
  // (+x: the working face, the shank's front) and backward. draft = front + back (+ the sides').
  std::vector<double> draft_front_N;
  std::vector<double> draft_back_N;
  std::vector<double> travel_m;  // of the tine from its start, at each sample
  // The draft per named part of the tine ("blade", "shank"), same samples.
  std::vector<std::string> part_names;
  std::vector<std::vector<double>> part_draft_N;
};

// The draft over the pass's fixed measuring stretch: mean and 95 % batch-means interval (10
// batches), and how far its last third differs from its first (a fraction of the mean).
struct MeasuredStretch {
  double from_m = 0, to_m = 0;  // of travel
  double t_begin_s = 0, t_end_s = 0;
  double mean_N = 0, ci_low_N = 0, ci_high_N = 0, std_error_N = 0;
  double drift_fraction = 0;
  std::vector<double> part_mean_N;  // per ForceSeries::part_names
  double vertical_N = 0, lateral_N = 0;
  std::size_t samples = 0;
};

// Forces are the whole tine's: with the symmetric half, twice the simulated half's (the lateral is
// the half's own, which the mirror image cancels).
struct TineRun {
  ForceSeries forces;
  MeasuredStretch stretch;   // the draft reported
  SteadyStateResult steady;  // of the draft: the detector's window, a check on the stretch
  double mean_vertical_N = 0, mean_lateral_N = 0;  // over the steady window (or the whole run)
  long sphere_steps = 0;
  double wall_s = 0;
  long removed_for_slot = 0;  // particles taken out where the tine is put in (those it would overlap)
  int contacts_at_end = 0;    // particle contacts on the tine in the last step
  double max_overlap_ratio = 0;  // largest overlap / radius of any contact during the run
  StepLog steps;                 // the pass's steps, each within the contacts' stable step
};

// Validates the treatment against the bed (InputError naming depth_cm, speed_kph or rake_deg),
// puts the tine in (particles in its way removed), drives it at the treatment's speed and
// records the forces every force_sample_interval_s.
TineRun run_tine(Bed& bed, const Fidelity& f, const Treatment& t, const TineRunOptions& o = {});

// Where the pass stops, before the far wall: the preset's clearance plus tine_stop_per_depth
// working depths, since the soil a deep tine pushes ahead reaches further forward.
double stop_before_end_m(const Fidelity& f, double depth_m);

// The tine's travel at a depth (pass_plan's travel).
double pass_length_m(const Fidelity& f, double depth_m, double rear_reach_m = 0);

// The at-rest state of a tine in soil: a bed filled, settled, skimmed and relaxed around a tine
// that stands in it from the start (at the bin's middle, tip at surface_z_m less the treatment's
// depth; surface_z_m: the same bed's surface without a tine), then the forces on it recorded for
// duration_s. Cutting a slot into a settled bed instead leaves the tine touching nothing: the
// cohesive soil stands the slot's walls. Not cached (one bed per call).
struct StandingTineRun {
  TineRun run;
  BedInfo bed;
  double depth_cm = 0;  // of the tip below the relaxed surface
};
StandingTineRun stand_tine_in_bed(const Fidelity& f, const ContactParameters& p, const Treatment& t,
                                  double surface_z_m, double duration_s, int threads = 0);

}  // namespace draftlab::scenario
