#pragma once
// Private state of System. Everything is a flat array (structure of arrays) so that the force
// loop streams through memory, reordering by cell is a permutation, and a checkpoint is a dump.
#include <cstdint>
#include <string>
#include <vector>

#include "draftlab/dem/contact/model.hpp"
#include "draftlab/dem/system.hpp"

// The per-step kernels are compiled twice on x86-64: for the baseline instruction set and for
// x86-64-v3 (AVX2, FMA), chosen once at load time by the CPU (GCC function multiversioning), so
// the portable build runs the wider code where the CPU has it. A build with -march=native
// (DRAFTLAB_DEM_NATIVE) needs no second copy.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define DRAFTLAB_DEM_KERNEL __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DRAFTLAB_DEM_KERNEL
#endif

namespace draftlab::dem {

enum : std::uint8_t { kBodySphere = 0, kBodyClump = 1 };
inline constexpr std::uint32_t kNoBody = 0xffffffffu;
inline constexpr std::uint32_t kNotCrossing = 0xffffffffu;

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
  // Every column, once: reordering, copying, appending and the checkpoint visit this list, so a
  // new column is one line here.
  template <class F>
  void for_each_column(F&& f) { columns(*this, f); }
  template <class F>
  void for_each_column(F&& f) const { columns(*this, f); }

  template <class Self, class F>
  static void columns(Self& s, F& f) {
    f(s.tag), f(s.kind), f(s.prescribed), f(s.x), f(s.v), f(s.w), f(s.q), f(s.mass), f(s.inv_mass), f(s.inertia);
    f(s.force), f(s.torque), f(s.sphere_begin), f(s.sphere_count);
  }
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
  std::vector<Vec3> force, torque;       // forward pairs and surfaces of the last force pass (about the centre)
  std::vector<Vec3> x_at_build;
  std::size_t size() const { return tag.size(); }
  // Every column, once (see Bodies).
  template <class F>
  void for_each_column(F&& f) { columns(*this, f); }
  template <class F>
  void for_each_column(F&& f) const { columns(*this, f); }

  template <class Self, class F>
  static void columns(Self& s, F& f) {
    f(s.body), f(s.tag), f(s.offset), f(s.radius), f(s.material), f(s.x), f(s.v), f(s.w), f(s.lever);
    f(s.inv_mass), f(s.force), f(s.torque), f(s.x_at_build);
  }
};

// v[k] = old v[rows[k]]: a table's column reordered or filtered to the given rows.
template <class T>
void select_rows(std::vector<T>& v, const std::vector<std::uint32_t>& rows) {
  std::vector<T> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) out[i] = v[rows[i]];
  v = std::move(out);
}

// After the bodies' rows were reordered or filtered (spheres following their bodies, in order):
// each body's first sphere and each sphere's body, from the sphere counts.
inline void renumber_spheres(Bodies& B, Spheres& S) {
  std::uint32_t next = 0;
  for (std::size_t b = 0; b < B.size(); ++b) {
    B.sphere_begin[b] = next;
    next += B.sphere_count[b];
    for (std::uint32_t k = B.sphere_begin[b]; k < next; ++k) S.body[k] = static_cast<std::uint32_t>(b);
  }
}

// The memory one contact carries from step to step (contact::History points into it), kept in
// the same columns for sphere pairs and sphere-surface contacts.
struct HistoryRow {
  Vec3 shear = Vec3::Zero(), roll = Vec3::Zero();
  std::uint8_t touching = 0;
  double plastic = 0;
  bool any() const { return touching || !shear.isZero(0) || !roll.isZero(0) || plastic != 0; }
  // The vectors as seen from the other body of a pair (sign -1).
  HistoryRow seen_with_sign(double sign) const { return {sign * shear, sign * roll, touching, plastic}; }
};

struct HistoryColumns {
  std::vector<Vec3> shear, roll;
  std::vector<std::uint8_t> touching;
  std::vector<double> plastic;  // EEPA: plastic overlap^n
  contact::History at(std::size_t k) { return {&shear[k], &roll[k], &touching[k], &plastic[k]}; }
  HistoryRow row(std::size_t k) const { return {shear[k], roll[k], touching[k], plastic[k]}; }
  void set_row(std::size_t k, const HistoryRow& h) {
    shear[k] = h.shear, roll[k] = h.roll, touching[k] = h.touching, plastic[k] = h.plastic;
  }
  void clear_history(std::size_t n) {
    shear.assign(n, Vec3::Zero()), roll.assign(n, Vec3::Zero()), touching.assign(n, 0), plastic.assign(n, 0.0);
  }
  template <class Self, class F>
  static void history_columns(Self& s, F& f) {
    f(s.shear), f(s.roll), f(s.touching), f(s.plastic);
  }
};

// Half neighbour list (each pair once, first < second) in CSR form by first sphere, per-pair
// history and per-step results, and the blocks that make the force pass race-free and
// independent of the thread count.
//
// Blocks: the spheres (ordered along the k-d curve of the cells at each rebuild) are cut into a power of two
// of consecutive ranges of about equal work (about 1024 spheres each), fixed by the lists and the
// settings alone (never by the thread count); a thread takes whole blocks. A pair whose second sphere lies in the first's
// block (most pairs) adds its reaction straight into the second sphere's running sum, kept in the
// thread's block scratch, before that sphere's turn comes. A pair that crosses blocks stores its
// reaction in its slot, and the per-body phase subtracts those through the crossing reverse list.
// Every sphere's sum thus runs in one fixed order (its in-block reverse pairs, its forward pairs,
// its surfaces, its crossing reverse pairs) whatever the number of threads.
// A crossing pair's stored reaction is zero whenever the pair is not active, so the gather needs
// no test (the force pass writes it when its pair is active or has just stopped being so).
struct Reaction {
  Vec3 force;   // on the second sphere, opposite sign
  Vec3 torque;  // about the second sphere's centre
};

struct Pairs : HistoryColumns {
  std::vector<std::uint32_t> begin;      // size n+1
  std::vector<std::uint32_t> second;
  std::vector<std::uint32_t> rev_begin;  // size n+1
  std::vector<std::uint32_t> rev_pair;   // slot -> pair
  std::vector<std::uint8_t> active;
  std::vector<double> overlap;           // of the last step, while active (for the elastic energy)
  // The saved columns (the checkpoint's), once; the scratch below is derived.
  template <class F>
  void for_each_column(F&& f) { columns(*this, f); }
  template <class Self, class F>
  static void columns(Self& s, F& f) {
    f(s.begin), f(s.second), f(s.rev_begin), f(s.rev_pair);
    history_columns(s, f);
    f(s.active), f(s.overlap);
  }
  // Derived from the lists (reset_scratch), not saved:
  std::vector<std::uint32_t> block_begin;       // blocks + 1 sphere bounds
  std::vector<std::uint32_t> cross_rev_begin;   // size n+1: sphere j's crossing reverse pairs' slots
  std::vector<std::uint32_t> cross_slot;        // by pair: its slot if it crosses, else kNotCrossing
  // By slot: the crossing pairs in the gather's order (by second sphere, in reverse-list order),
  // so the per-body phase reads them front to back, which the prefetcher can follow even when
  // another core wrote them. Indexed by pair and read through the reverse list, the gather
  // was ~5x a sphere's integration per reaction (4,787 spheres, 2 threads, measured).
  std::vector<Reaction> reaction;
  std::uint32_t largest_block = 0;
  std::size_t size() const { return second.size(); }
  std::size_t blocks() const { return block_begin.empty() ? 0 : block_begin.size() - 1; }
  // Derives the blocks and the crossing reverse list and clears the reactions; called after the
  // lists are built or read back. surface_begin: the sphere-surface candidates' CSR.
  void reset_scratch(const std::vector<std::uint32_t>& surface_begin, long parallel_threshold);
};

// Sphere-surface (plane or triangle) candidates in CSR form by sphere.
struct SurfaceContacts : HistoryColumns {
  std::vector<std::uint32_t> begin;  // size n+1
  std::vector<std::uint32_t> surface;
  std::vector<std::uint32_t> element;  // triangle (0 for planes)
  std::vector<std::uint8_t> active;
  std::vector<Vec3> force;             // on the sphere
  std::vector<Vec3> torque;            // rolling torque on the sphere
  std::vector<Vec3> point;             // contact point (world)
  std::vector<Vec3> closest;           // closest point of the surface to the sphere centre
  std::vector<std::uint8_t> feature;   // triangle feature of the closest point (scratch)
  std::vector<double> overlap;         // of the last step, while active
  std::size_t size() const { return surface.size(); }
  // Every column, once (the checkpoint's and the rebuild's).
  template <class F>
  void for_each_column(F&& f) { columns(*this, f); }
  template <class Self, class F>
  static void columns(Self& s, F& f) {
    f(s.begin), f(s.surface), f(s.element);
    history_columns(s, f);
    f(s.active), f(s.force), f(s.torque), f(s.point), f(s.closest), f(s.feature), f(s.overlap);
  }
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

// What one thread found in one phase of a step; read by every thread after the barrier that
// ends the phase (max and integer sums, so the order of the threads does not matter).
struct alignas(64) PhaseStats {
  double max_overlap_ratio = 0;
  double max_tangential_rate = 0;  // largest 2 St max(1/m_i, 1/m_j) of an active contact, 1/s^2
  long active_pairs = 0, active_surface = 0;
  double max_displacement2 = 0;  // since the last list build
  double max_speed2 = 0;
  bool non_finite = false;
};

// Which parts of the per-body phase run: the gather of contact forces into bodies, the second
// half kick that ends a step, and the first half kick plus drift that begins the next one.
struct BodyPhase {
  bool gather = false;
  bool end_step = false;
  bool begin_step = false;
};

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
  // The loads on walls and meshes are summed from the surface contacts when asked for, not after
  // every force pass: a serial pass over every candidate in one thread that pulled the other
  // threads' contact data into its cache each step.
  bool loads_stale = false;
  bool step_checked = false;  // dt checked against the spheres present
  double max_overlap = 0;
  double max_tangential_rate = 0;  // of the last force pass (PhaseStats); checkpointed, for the step rule
  std::size_t active_pairs = 0, active_surface = 0;

  // Derived when the lists are built.
  double skin = 0;
  double range = 0;  // JKR: largest gap a contact survives

  int threads() const;
  void refresh_table();
  void check_time_step() const;
  void update_spheres();
  bool needs_rebuild() const;
  bool needs_rebuild(double max_displacement2) const;
  std::pair<long, long> body_part(int tid, int team) const;
  // History of one contact: pair (key_hi = both tags, smaller first) or sphere-surface
  // (key_hi = the sphere's tag, key_lo = surface and element).
  struct SavedContact {
    std::uint64_t key_hi, key_lo;
    HistoryRow history;
    bool operator<(const SavedContact& o) const {
      return key_hi != o.key_hi ? key_hi < o.key_hi : key_lo < o.key_lo;
    }
  };
  struct ContactHistory {
    std::vector<SavedContact> pairs, surfaces;  // each sorted
  };
  ContactHistory saved_history() const;
  double contact_range(double r_max) const;
  void require_interactions() const;
  void rebuild();
  void rebuild(ContactHistory history);
  // The steps themselves (stepper.cpp): one OpenMP parallel region per run of steps between
  // neighbour-list rebuilds, two barriers per step.
  void run_steps(long n);
  enum class Entry { fresh, begin_step, mid_step };
  struct RegionEnd {
    bool done = false;
    std::string error;  // non-empty: the InstabilityError to throw
  };
  RegionEnd run_region(Entry entry, long& steps_left);
  // Phase kernels over a range of spheres / bodies, called by each thread for its own range.
  // Blocks [k0, k1) of the force pass; acc holds 2 x Pairs::largest_block vectors.
  void contacts_range(long k0, long k1, Vec3* acc, PhaseStats& st);
  void bodies_range(long b0, long b1, BodyPhase what, PhaseStats& st);
  void surface_loads();
  void refresh_surface_loads() {
    if (loads_stale) surface_loads(), loads_stale = false;
  }
  void move_surfaces(double dt);
  std::size_t index_of(BodyId id) const;
  void append_body_spheres(std::size_t b, const std::vector<ClumpSphere>& s, int material);
};

}  // namespace draftlab::dem
