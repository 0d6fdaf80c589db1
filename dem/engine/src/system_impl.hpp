#pragma once
// Private state of System. Everything is a flat array (structure of arrays) so that the force
// loop streams through memory, reordering by cell is a permutation, and a checkpoint is a dump.
#include <cstdint>
#include <vector>

#include "draftlab/dem/system.hpp"

namespace draftlab::dem {

enum : std::uint8_t { kBodySphere = 0, kBodyClump = 1 };
inline constexpr std::uint32_t kNoBody = 0xffffffffu;

struct Bodies {
  std::vector<BodyId> tag;
  std::vector<std::uint8_t> kind;
  std::vector<std::uint8_t> prescribed;  // moves with its velocity, ignores forces
  std::vector<Vec3> x, v, w;             // centre of mass, velocity, angular velocity (world)
  std::vector<Quat> q;                   // principal frame -> world
  std::vector<double> mass, inv_mass;
  std::vector<Vec3> inertia;             // principal moments
  std::vector<Vec3> force, torque;       // last contact force and torque (without gravity)
  std::vector<std::uint32_t> sphere_begin, sphere_count;
  std::size_t size() const { return tag.size(); }
};

struct Spheres {
  std::vector<std::uint32_t> body;
  std::vector<std::uint32_t> tag;        // stable id keying the contact history
  std::vector<Vec3> offset;              // in the body's principal frame
  std::vector<double> radius;
  std::vector<std::uint16_t> material;
  std::vector<Vec3> x, v, w;             // world centre, centre velocity, body angular velocity
  std::vector<Vec3> lever;               // world offset from the body centre
  std::vector<double> inv_mass;          // of the body (0 when prescribed)
  std::vector<Vec3> force, torque;       // gathered from the contacts (torque about the sphere centre)
  std::vector<Vec3> x_at_build;
  std::size_t size() const { return tag.size(); }
};

// Half neighbour list (each pair once, first < second) in CSR form by first sphere, plus the
// reverse index used by the race-free gather, and per-pair history and per-step results.
struct Pairs {
  std::vector<std::uint32_t> begin;      // size n+1
  std::vector<std::uint32_t> second;
  std::vector<std::uint32_t> rev_begin;  // size n+1
  std::vector<std::uint32_t> rev_pair;
  std::vector<Vec3> shear, roll;
  std::vector<std::uint8_t> touching;
  std::vector<std::uint8_t> active;
  std::vector<Vec3> force, torque_i, torque_j;  // force on first; torques about each centre
  std::vector<double> elastic_energy;
  std::size_t size() const { return second.size(); }
};

// Sphere-surface (plane or triangle) candidates in CSR form by sphere.
struct SurfaceContacts {
  std::vector<std::uint32_t> begin;  // size n+1
  std::vector<std::uint32_t> surface;
  std::vector<std::uint32_t> element;  // triangle (0 for planes)
  std::vector<Vec3> shear, roll;
  std::vector<std::uint8_t> touching;
  std::vector<std::uint8_t> active;
  std::vector<Vec3> force;             // on the sphere
  std::vector<Vec3> torque;            // rolling torque on the sphere
  std::vector<Vec3> point;             // contact point (world)
  std::vector<Vec3> closest;           // closest point of the surface to the sphere centre
  std::vector<std::uint8_t> feature;   // triangle feature of the closest point (scratch)
  std::vector<double> elastic_energy;
  std::size_t size() const { return surface.size(); }
};

struct Surface {
  std::string name;
  bool is_mesh = false;
  int material = 0;
  Plane plane;
  TriangleMesh mesh;
  Motion motion;
  double moved_since_build = 0;  // bound on how far any point of it moved
  SurfaceLoad load;
};

void check_speeds(const Bodies& b, double limit_m_per_s, long step, double time, int threads, long parallel_threshold);

struct System::Impl {
  Settings settings;
  std::vector<Material> materials;
  std::vector<std::vector<std::optional<Interaction>>> interactions;
  std::vector<PairCoefficients> table;  // materials^2, rebuilt when materials change
  bool table_dirty = true;

  Bodies bodies;
  Spheres spheres;
  Pairs pairs;
  SurfaceContacts contacts;
  std::vector<Surface> surfaces;

  std::vector<std::uint32_t> body_index;  // tag -> internal index (kNoBody when removed)
  BodyId next_body_tag = 0;
  std::uint32_t next_sphere_tag = 0;
  double dt = 0;
  double time = 0;
  long steps = 0;
  std::size_t rebuilds = 0;
  bool lists_dirty = true;    // a body was added or removed
  bool forces_valid = false;  // forces belong to the current positions
  bool step_checked = false;  // dt checked against the spheres present
  double max_overlap = 0;
  std::size_t active_pairs = 0, active_surface = 0;

  // Derived when the lists are built.
  double skin = 0;
  double range = 0;  // JKR: largest gap a contact survives

  int threads() const;
  void refresh_table();
  void check_time_step() const;
  void update_spheres();
  bool needs_rebuild() const;
  void rebuild();
  void compute_forces();
  void integrate_first_half();
  void integrate_second_half();
  void move_surfaces(double dt);
  std::size_t index_of(BodyId id) const;
  void append_body_spheres(std::size_t b, const std::vector<ClumpSphere>& s, int material);
};

}  // namespace draftlab::dem
