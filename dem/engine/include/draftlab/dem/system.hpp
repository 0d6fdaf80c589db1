#pragma once
// The DEM system: bodies (spheres and rigid clumps) held as structure of arrays, materials and
// per-pair interactions, plane walls and triangle meshes with prescribed motion, and the explicit
// velocity-Verlet integrator. Contact detection (cell grid, Verlet lists with a skin, particles
// reordered by cell) is apart from the force laws (contact/) and from integration.
//
//   System sys({.gravity = {0, 0, -9.81}});
//   int soil = sys.add_material({"soil", 1e7, 0.25, 1818});
//   sys.set_interaction(soil, soil, {.restitution = 0.2, .static_friction = 0.4, ...});
//   BodyId b = sys.add_sphere({0, 0, 0.01}, 0.004, soil);
//   int floor = sys.add_plane({{0, 0, 0}, {0, 0, 1}}, steel);
//   sys.set_time_step(0.2 * sys.rayleigh_time_step());
//   sys.run(1000);
//   Vec3 x = sys.position(b);
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/dem/clump.hpp"
#include "draftlab/dem/geometry/mesh.hpp"
#include "draftlab/dem/material.hpp"
#include "draftlab/dem/types.hpp"

namespace draftlab::dem {

struct Settings {
  Vec3 gravity = Vec3(0, 0, -9.81);
  // Verlet skin added to the contact range; 0 picks half the largest sphere radius.
  double skin_m = 0;
  // Steps above this fraction of the Rayleigh step are refused as unstable.
  double max_rayleigh_fraction = 0.5;
  // Abort when an overlap exceeds this fraction of the smaller radius, or a speed this limit.
  double overlap_limit = 0.25;
  double speed_limit_m_per_s = 300;
  // OpenMP threads for the force loop; 0 = the OpenMP default. Results do not depend on it.
  int threads = 0;
  // Loops over fewer items than this run on one thread (fork/join costs more than it saves).
  long parallel_threshold = 512;
};

// Thrown when the state blows up (overlap, speed or a non-finite number): names step, time and cause.
// The state after it is for diagnosis only: the step that failed may be partly made.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Prescribed rigid motion of a wall or mesh: v + omega x (x - pivot), the pivot moving with v.
struct Motion {
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  Vec3 pivot = Vec3::Zero();
};

// Force and torque (about the pivot) the particles exert on a wall or mesh in the last step.
struct SurfaceLoad {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  std::vector<Vec3> triangle_force;  // per triangle (empty for planes)
  int contacts = 0;
};

struct BodyState {
  BodyId id;
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
  Quat orientation;
  double mass_kg;
  int spheres;
};

class System {
 public:
  explicit System(Settings settings = {});
  ~System();
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  // --- set-up -------------------------------------------------------------------------------
  int add_material(const Material& m);
  void set_interaction(int material_a, int material_b, const Interaction& in);
  const Material& material(int id) const;
  const PairCoefficients& coefficients(int material_a, int material_b) const;
  // The interaction set for a pair, or none.
  std::optional<Interaction> interaction(int material_a, int material_b) const;
  int material_count() const;

  BodyId add_sphere(const Vec3& position, double radius_m, int material, const Vec3& velocity = Vec3::Zero(),
                    const Vec3& angular_velocity = Vec3::Zero());
  BodyId add_clump(const ClumpTemplate& clump, const Vec3& centre, const Quat& orientation, int material,
                   const Vec3& velocity = Vec3::Zero(), const Vec3& angular_velocity = Vec3::Zero());
  // A body that moves with a prescribed velocity and ignores forces (e.g. a probe).
  void set_prescribed_velocity(BodyId body, const Vec3& velocity, const Vec3& angular_velocity = Vec3::Zero());
  void remove_bodies(const std::function<bool(const BodyState&)>& predicate);
  // Gives every sphere of the bodies the predicate picks the contact material `material` (e.g. a
  // stronger soil below a depth). Masses stay: a material of another density is refused
  // (std::invalid_argument). Returns how many bodies changed.
  std::size_t set_material(const std::function<bool(const BodyState&)>& predicate, int material);

  int add_plane(const Plane& plane, int material, const Motion& motion = {}, const std::string& name = "plane");
  // Five (open_top) or six inward-facing planes of an axis-aligned box; returns the first id.
  int add_box(const Vec3& lo, const Vec3& hi, int material, bool open_top = true);
  int add_mesh(TriangleMesh mesh, int material, const Motion& motion = {}, const std::string& name = "mesh");
  void set_motion(int surface, const Motion& motion);

  // Smallest Rayleigh step over the spheres present.
  double rayleigh_time_step() const;
  // Throws InputError when dt exceeds max_rayleigh_fraction of the Rayleigh step.
  void set_time_step(double dt_s);
  void set_threads(int threads);
  void set_gravity(const Vec3& g);

  // --- running ------------------------------------------------------------------------------
  // Rebuild the neighbour lists (and reorder the bodies for locality) at the next step, as after
  // adding bodies; e.g. for a state read from a checkpoint written by an older ordering.
  void request_rebuild();
  void step();
  void run(long steps);

  // --- queries ------------------------------------------------------------------------------
  double time_s() const;
  long step_count() const;
  double time_step_s() const;
  std::size_t body_count() const;
  std::size_t sphere_count() const;
  bool has_body(BodyId id) const;
  BodyState body(BodyId id) const;
  std::vector<BodyState> bodies() const;  // in internal (cell) order
  Vec3 position(BodyId id) const;
  Vec3 velocity(BodyId id) const;
  Vec3 angular_velocity(BodyId id) const;
  Quat orientation(BodyId id) const;
  // Net force and torque on a body in the last step (contacts only, without gravity).
  Vec3 contact_force(BodyId id) const;

  std::span<const Vec3> sphere_positions() const;
  std::span<const double> sphere_radii() const;
  std::span<const std::uint16_t> sphere_materials() const;
  std::vector<Vec3> sphere_velocities() const;  // centre velocities at the current time
  std::vector<BodyId> sphere_bodies() const;

  double kinetic_energy_J() const;       // translational + rotational
  double potential_energy_J() const;     // gravity, zero at the origin
  // Hertz normal springs 2/5 Fn delta of every active contact, whatever its normal law (exact for
  // Hertz; no tangential part).
  double elastic_energy_J() const;
  std::size_t contact_count() const;     // active sphere-sphere contacts in the last step
  std::size_t surface_contact_count() const;
  double max_overlap_ratio() const;      // largest overlap / smaller radius in the last step
  // The largest time step at which the stiffest contact of the last step stays stable. Its model:
  // a sphere turning against six such contacts, w^2 = 7.5 k with k = 2 St max(1/m_i, 1/m_j)
  // (St the Mindlin stiffness; for equal free spheres 2.5 z St / m, for a sphere in a cage of
  // fixed ones above its 10 St / m), damped at the most damped pair's normal ratio times
  // sqrt(7.5); velocity Verlet, its dashpots at the half-step velocity, holds such a mode while
  // w dt < 2 (sqrt(1 + zeta^2) - zeta). Hertz contacts stiffen with the overlap, so under stress
  // (soft particles, a lab's confining pressure) this falls below the Rayleigh step's fraction;
  // beyond it the spheres spin up until the Coulomb cap holds them, and a frictional packing
  // shears like a frictionless one. Infinite before the first step or without contacts.
  double contact_time_step_s() const;
  std::size_t neighbour_rebuilds() const;

  std::size_t surface_count() const;
  const std::string& surface_name(int surface) const;
  const SurfaceLoad& surface_load(int surface) const;
  const TriangleMesh* mesh(int surface) const;  // nullptr for planes
  Plane plane(int surface) const;                // throws for meshes

  // --- persistence (io/) -------------------------------------------------------------------
  // The complete state, including neighbour lists and contact history, so that a restart
  // continues bit for bit. Written whole or not at all (core's write_file_replacing).
  void write_checkpoint(const std::filesystem::path& file) const;
  static System read_checkpoint(const std::filesystem::path& file);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace draftlab::dem
