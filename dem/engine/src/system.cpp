#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/contact/normal/hertz.hpp"
#include "system_impl.hpp"

namespace draftlab::dem {

System::System(Settings settings) : impl_(std::make_unique<Impl>()) { impl_->settings = settings; }
System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

int System::Impl::threads() const { return settings.threads > 0 ? settings.threads : omp_get_max_threads(); }

// --- materials --------------------------------------------------------------------------------

int System::add_material(const Material& m) {
  pair_coefficients(m, m, Interaction{});  // validates the material
  impl_->materials.push_back(m);
  for (auto& row : impl_->interactions) row.resize(impl_->materials.size());
  impl_->interactions.emplace_back(impl_->materials.size());
  impl_->table_dirty = true;
  return static_cast<int>(impl_->materials.size()) - 1;
}

void System::set_interaction(int a, int b, const Interaction& in) {
  const int n = static_cast<int>(impl_->materials.size());
  if (a < 0 || a >= n || b < 0 || b >= n) throw InputError({.field = "material"}, "unknown material id");
  pair_coefficients(impl_->materials[a], impl_->materials[b], in);  // validates
  impl_->interactions[a][b] = in;
  impl_->interactions[b][a] = in;
  impl_->table_dirty = true;
  impl_->forces_valid = false;
}

const Material& System::material(int id) const { return impl_->materials.at(id); }

std::optional<Interaction> System::interaction(int a, int b) const { return impl_->interactions.at(a).at(b); }

int System::material_count() const { return static_cast<int>(impl_->materials.size()); }

void System::Impl::refresh_table() {
  if (!table_dirty) return;
  const std::size_t n = materials.size();
  table.assign(n * n, PairCoefficients{});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (interactions[a][b]) table[a * n + b] = pair_coefficients(materials[a], materials[b], *interactions[a][b]);
  table_dirty = false;
}

const PairCoefficients& System::coefficients(int a, int b) const {
  impl_->refresh_table();
  if (!impl_->interactions.at(a).at(b))
    throw InputError({.field = "interaction"}, "no interaction set between materials '" + impl_->materials[a].name +
                                                   "' and '" + impl_->materials[b].name + "'");
  return impl_->table[a * impl_->materials.size() + b];
}

// --- bodies -----------------------------------------------------------------------------------

namespace {

// Appends one row to every column of a table (Bodies, Spheres), so the table stays rectangular
// whatever columns it gains; the caller then sets the row's values.
template <class Table>
std::size_t append_row(Table& t) {
  const std::size_t k = t.size();
  t.for_each_column([](auto& v) { v.emplace_back(); });
  return k;
}

}  // namespace

void System::Impl::append_body_spheres(std::size_t b, const std::vector<ClumpSphere>& s, int material) {
  bodies.sphere_begin[b] = static_cast<std::uint32_t>(spheres.size());
  bodies.sphere_count[b] = static_cast<std::uint32_t>(s.size());
  const Mat3 r = bodies.q[b].toRotationMatrix();
  for (const auto& sp : s) {
    const std::size_t k = append_row(spheres);
    Spheres& S = spheres;
    S.body[k] = static_cast<std::uint32_t>(b);
    S.tag[k] = next_sphere_tag++;
    S.offset[k] = sp.position;
    S.radius[k] = sp.radius;
    S.material[k] = static_cast<std::uint16_t>(material);
    S.lever[k] = r * sp.position;
    S.x[k] = bodies.x[b] + S.lever[k];
    S.v[k] = bodies.v[b] + bodies.w[b].cross(S.lever[k]);
    S.w[k] = bodies.w[b];
    S.inv_mass[k] = bodies.inv_mass[b];
    S.force[k] = Vec3::Zero();
    S.torque[k] = Vec3::Zero();
    S.x_at_build[k] = S.x[k];
  }
}

namespace {

void check_material_id(const System::Impl& s, int material) {
  if (material < 0 || material >= static_cast<int>(s.materials.size()))
    throw InputError({.field = "material"}, "unknown material id " + std::to_string(material));
}

void check_finite(const Vec3& v, const char* field) {
  if (!v.allFinite()) throw InputError({.field = field}, "must be finite");
}

}  // namespace

static BodyId push_body(System::Impl& s, std::uint8_t kind, const Vec3& x, const Vec3& v, const Vec3& w,
                        const Quat& q, double mass, const Vec3& inertia) {
  Bodies& b = s.bodies;
  const BodyId id = s.next_body_tag++;
  const std::size_t k = append_row(b);
  b.tag[k] = id;
  b.kind[k] = kind;
  b.prescribed[k] = 0;
  b.x[k] = x;
  b.v[k] = v;
  b.w[k] = w;
  b.q[k] = q.normalized();
  b.mass[k] = mass;
  b.inv_mass[k] = 1.0 / mass;
  b.inertia[k] = inertia;
  b.force[k] = Vec3::Zero();
  b.torque[k] = Vec3::Zero();
  b.sphere_begin[k] = 0;  // set by append_body_spheres
  b.sphere_count[k] = 0;
  s.body_index.push_back(static_cast<std::uint32_t>(k));
  s.lists_dirty = true;
  s.forces_valid = false;
  return id;
}

BodyId System::add_sphere(const Vec3& x, double r, int material, const Vec3& v, const Vec3& w) {
  check_material_id(*impl_, material);
  if (!(r > 0)) throw InputError({.field = "radius_m"}, "sphere radius must be > 0");
  check_finite(x, "position");
  check_finite(v, "velocity");
  check_finite(w, "angular_velocity");
  const double rho = impl_->materials[material].density_kg_per_m3;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double I = 0.4 * m * r * r;
  const BodyId id = push_body(*impl_, kBodySphere, x, v, w, Quat::Identity(), m, Vec3::Constant(I));
  impl_->append_body_spheres(impl_->bodies.size() - 1, {{Vec3::Zero(), r}}, material);
  return id;
}

BodyId System::add_clump(const ClumpTemplate& c, const Vec3& centre, const Quat& q, int material, const Vec3& v,
                         const Vec3& w) {
  check_material_id(*impl_, material);
  if (c.spheres.empty() || !(c.mass_kg > 0)) throw InputError({.field = "clump"}, "clump template is empty");
  check_finite(centre, "position");
  const BodyId id = push_body(*impl_, kBodyClump, centre, v, w, q, c.mass_kg, c.principal_inertia);
  impl_->append_body_spheres(impl_->bodies.size() - 1, c.spheres, material);
  return id;
}

std::size_t System::Impl::index_of(BodyId id) const {
  if (id >= body_index.size() || body_index[id] == kNoBody)
    throw InputError({.field = "body"}, "no body with id " + std::to_string(id));
  return body_index[id];
}

void System::set_prescribed_velocity(BodyId id, const Vec3& v, const Vec3& w) {
  const std::size_t b = impl_->index_of(id);
  Bodies& B = impl_->bodies;
  B.prescribed[b] = 1;
  B.v[b] = v;
  B.w[b] = w;
  B.inv_mass[b] = 0;
  for (std::uint32_t s = B.sphere_begin[b]; s < B.sphere_begin[b] + B.sphere_count[b]; ++s) impl_->spheres.inv_mass[s] = 0;
  impl_->update_spheres();
  impl_->forces_valid = false;
}

void System::remove_bodies(const std::function<bool(const BodyState&)>& predicate) {
  const std::vector<BodyState> all = bodies();
  std::vector<char> keep(all.size(), 1);
  bool any = false;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (predicate(all[i])) keep[i] = 0, any = true;
  if (!any) return;
  Impl& s = *impl_;
  // The lists index the spheres by position, which the removal shifts: the loads of the last
  // step and the contacts' history are taken from them first, and the lists are built anew
  // over the spheres that stay (a checkpoint written next holds lists that fit them).
  s.refresh_surface_loads();
  Impl::ContactHistory history = s.saved_history();
  std::vector<std::uint32_t> kept_bodies, kept_spheres;
  for (std::size_t b = 0; b < all.size(); ++b) {
    if (!keep[b]) {
      s.body_index[s.bodies.tag[b]] = kNoBody;
      continue;
    }
    kept_bodies.push_back(static_cast<std::uint32_t>(b));
    for (std::uint32_t k = 0; k < s.bodies.sphere_count[b]; ++k) kept_spheres.push_back(s.bodies.sphere_begin[b] + k);
  }
  s.bodies.for_each_column([&](auto& v) { select_rows(v, kept_bodies); });
  s.spheres.for_each_column([&](auto& v) { select_rows(v, kept_spheres); });
  renumber_spheres(s.bodies, s.spheres);
  for (std::size_t b = 0; b < s.bodies.size(); ++b) s.body_index[s.bodies.tag[b]] = static_cast<std::uint32_t>(b);
  s.forces_valid = false;
  if (s.bodies.size() == 0) {
    s.pairs = {};
    s.contacts = {};
    s.lists_dirty = true;
    return;
  }
  s.refresh_table();  // the lists' reach depends on the pairs' coefficients
  s.update_spheres();
  s.rebuild(std::move(history));
}

std::size_t System::set_material(const std::function<bool(const BodyState&)>& predicate, int material) {
  check_material_id(*impl_, material);
  Impl& s = *impl_;
  const std::vector<BodyState> all = bodies();
  std::size_t changed = 0;
  for (std::size_t b = 0; b < all.size(); ++b) {
    if (!predicate(all[b])) continue;
    const std::uint32_t first = s.bodies.sphere_begin[b];
    for (std::uint32_t k = 0; k < s.bodies.sphere_count[b]; ++k) {
      std::uint16_t& m = s.spheres.material[first + k];
      if (s.materials[m].density_kg_per_m3 != s.materials[material].density_kg_per_m3)
        throw std::invalid_argument("set_material: '" + s.materials[material].name + "' has another density than '" +
                                    s.materials[m].name + "' (the bodies' masses would be wrong)");
      m = static_cast<std::uint16_t>(material);
    }
    ++changed;
  }
  // The pairs' coefficients (and the contact range) are taken at the next list build.
  if (changed > 0) s.lists_dirty = true, s.forces_valid = false;
  return changed;
}

// --- surfaces ---------------------------------------------------------------------------------

int System::add_plane(const Plane& p, int material, const Motion& motion, const std::string& name) {
  check_material_id(*impl_, material);
  if (!(p.normal.norm() > 0)) throw InputError({.field = "normal"}, "plane normal must be non-zero");
  Surface s;
  s.name = name;
  s.material = material;
  s.plane = {p.point, p.normal.normalized()};
  s.motion = motion;
  impl_->surfaces.push_back(std::move(s));
  impl_->lists_dirty = true;
  impl_->forces_valid = false;
  return static_cast<int>(impl_->surfaces.size()) - 1;
}

int System::add_box(const Vec3& lo, const Vec3& hi, int material, bool open_top) {
  const int first = add_plane({lo, {1, 0, 0}}, material, {}, "box_x_min");
  add_plane({hi, {-1, 0, 0}}, material, {}, "box_x_max");
  add_plane({lo, {0, 1, 0}}, material, {}, "box_y_min");
  add_plane({hi, {0, -1, 0}}, material, {}, "box_y_max");
  add_plane({lo, {0, 0, 1}}, material, {}, "box_z_min");
  if (!open_top) add_plane({hi, {0, 0, -1}}, material, {}, "box_z_max");
  return first;
}

int System::add_mesh(TriangleMesh mesh, int material, const Motion& motion, const std::string& name) {
  check_material_id(*impl_, material);
  if (mesh.triangles.empty()) throw InputError({.field = name}, "mesh has no triangles");
  for (const auto& t : mesh.triangles)
    for (int k : t)
      if (k < 0 || k >= static_cast<int>(mesh.vertices.size()))
        throw InputError({.field = name}, "triangle refers to a missing vertex");
  Surface s;
  s.name = name;
  s.is_mesh = true;
  s.material = material;
  s.load.triangle_force.assign(mesh.triangles.size(), Vec3::Zero());
  s.mesh = std::move(mesh);
  s.motion = motion;
  impl_->surfaces.push_back(std::move(s));
  impl_->lists_dirty = true;
  impl_->forces_valid = false;
  return static_cast<int>(impl_->surfaces.size()) - 1;
}

void System::set_motion(int surface, const Motion& motion) { impl_->surfaces.at(surface).motion = motion; }

void System::Impl::move_surfaces(double h) {
  for (auto& s : surfaces) {
    const Motion& m = s.motion;
    const double w = m.angular_velocity.norm();
    if (m.velocity.isZero(0) && w == 0) continue;
    const Eigen::AngleAxisd rot(w * h, w > 0 ? Vec3(m.angular_velocity / w) : Vec3::UnitZ());
    const Mat3 R = rot.toRotationMatrix();
    double moved = 0;
    auto move = [&](Vec3& p) {
      const Vec3 np = m.pivot + m.velocity * h + R * (p - m.pivot);
      moved = std::max(moved, (np - p).norm());
      p = np;
    };
    if (s.is_mesh) {
      for (auto& v : s.mesh.vertices) move(v);
    } else {
      // A plane is unbounded: its displacement along the normal is what brings it nearer.
      const Vec3 old = s.plane.point;
      move(s.plane.point);
      s.plane.normal = (R * s.plane.normal).normalized();
      moved = std::abs((s.plane.point - old).dot(s.plane.normal)) + (w > 0 ? 1e300 : 0.0);
    }
    s.motion.pivot += m.velocity * h;
    s.moved_since_build += moved;
  }
}

// --- time step --------------------------------------------------------------------------------

double System::rayleigh_time_step() const {
  double t = 1e300;
  for (std::size_t i = 0; i < impl_->spheres.size(); ++i)
    t = std::min(t, dem::rayleigh_time_step(impl_->spheres.radius[i], impl_->materials[impl_->spheres.material[i]]));
  if (t == 1e300) throw InputError({.field = "time_step_s"}, "the Rayleigh step needs at least one sphere");
  return t;
}

namespace {

// How much faster than a lone sphere a clump's contact can ring. Spheres of a clump whose centres
// lie within the smaller radius of each other nearly coincide, so a sphere touching one touches
// them all: two clumps with n such spheres each touch through up to n x n pairs, n^2 times a
// pair's stiffness on the clump's mass M instead of a sphere's m, a frequency sqrt(n^2 m / M)
// times a sphere pair's (the thesis's clumps: 3 spheres, M = 1.06 m, 2.9 times). Spheres further
// apart touch others one or two at a time, and the factor is 1.
double clump_frequency_factor(const System::Impl& s, std::size_t b) {
  const std::uint32_t first = s.bodies.sphere_begin[b], n = s.bodies.sphere_count[b];
  double factor = 1;
  for (std::uint32_t i = first; i < first + n; ++i) {
    int together = 0;
    for (std::uint32_t j = first; j < first + n; ++j)
      if ((s.spheres.offset[i] - s.spheres.offset[j]).norm() <= std::min(s.spheres.radius[i], s.spheres.radius[j]))
        ++together;
    const double r = s.spheres.radius[i];
    const double sphere_mass = s.materials[s.spheres.material[i]].density_kg_per_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    factor = std::max(factor, std::sqrt(together * together * sphere_mass / s.bodies.mass[b]));
  }
  return factor;
}

}  // namespace

void System::Impl::check_time_step() const {
  if (!(dt > 0)) throw InputError({.field = "time_step_s"}, "set a time step > 0 before stepping");
  // tr: the smallest sphere's Rayleigh step; tr_clumps: the smallest of a clump's own, divided by
  // its frequency factor, over the clumps whose factor is above 1.
  double tr = 1e300, tr_clumps = 1e300, factor_at = 1;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    double t = 1e300;
    for (std::uint32_t i = bodies.sphere_begin[b]; i < bodies.sphere_begin[b] + bodies.sphere_count[b]; ++i)
      t = std::min(t, dem::rayleigh_time_step(spheres.radius[i], materials[spheres.material[i]]));
    tr = std::min(tr, t);
    const double factor = bodies.sphere_count[b] > 1 ? clump_frequency_factor(*this, b) : 1.0;
    if (factor > 1 && t / factor < tr_clumps) tr_clumps = t / factor, factor_at = factor;
  }
  const double limit = settings.max_rayleigh_fraction * std::min(tr, tr_clumps);
  if (dt > limit) {
    std::ostringstream m;
    m << "time step " << dt << " s exceeds " << settings.max_rayleigh_fraction * 100 << " % of ";
    if (tr_clumps < tr)
      m << "the Rayleigh step of a clump's spheres, " << tr_clumps * factor_at << " s, divided by " << factor_at
        << " (its spheres nearly coincide, so its contacts are that much stiffer for its mass: "
        << tr_clumps << " s)";
    else
      m << "the Rayleigh step " << tr << " s of the smallest sphere";
    m << "; the explicit integration would be unstable";
    throw InputError({.field = "time_step_s"}, m.str());
  }
}

void System::set_time_step(double dt) {
  const double old = impl_->dt;
  impl_->dt = dt;
  impl_->step_checked = false;
  if (impl_->spheres.size() > 0) {
    try {
      impl_->check_time_step();
    } catch (...) {
      impl_->dt = old;
      throw;
    }
  } else if (!(dt > 0)) {
    impl_->dt = old;
    throw InputError({.field = "time_step_s"}, "time step must be > 0");
  }
}

void System::set_threads(int threads) { impl_->settings.threads = threads; }
void System::set_gravity(const Vec3& g) {
  check_finite(g, "gravity");
  impl_->settings.gravity = g;
}

// --- stepping (velocity Verlet; the loop is in stepper.cpp) ----------------------------------

namespace {

Mat3 world_inertia(const Quat& q, const Vec3& I) {
  const Mat3 R = q.toRotationMatrix();
  return R * I.asDiagonal() * R.transpose();
}

// Elastic energy stored in a Hertz contact: integral of 4/3 E* sqrt(R) d^3/2 = 2/5 Fn delta.
double hertz_energy(const PairCoefficients& c, double r_eff, double delta) {
  if (delta <= 0) return 0;
  return 0.4 * contact::hertz_elastic_force(c.E_eff, r_eff, std::sqrt(r_eff * delta)) * delta;
}

}  // namespace

void System::Impl::update_spheres() {
  Spheres& S = spheres;
  const Bodies& B = bodies;
  const long n = static_cast<long>(S.size());
#pragma omp parallel for schedule(static) num_threads(threads()) if (n > settings.parallel_threshold)
  for (long i = 0; i < n; ++i) {
    const std::uint32_t b = S.body[i];
    if (B.kind[b] == kBodySphere) {
      S.x[i] = B.x[b];
      S.v[i] = B.v[b];
    } else {
      S.lever[i] = B.q[b] * S.offset[i];
      S.x[i] = B.x[b] + S.lever[i];
      S.v[i] = B.v[b] + B.w[b].cross(S.lever[i]);
    }
    S.w[i] = B.w[b];
  }
}

void System::request_rebuild() { impl_->lists_dirty = true; }

void System::step() { run(1); }

void System::run(long n) {
  if (n <= 0) return;
  Impl& s = *impl_;
  if (!s.step_checked || s.lists_dirty) s.check_time_step();
  s.step_checked = true;
  s.refresh_table();
  s.run_steps(n);
}

// --- queries ----------------------------------------------------------------------------------

double System::time_s() const { return impl_->time; }
long System::step_count() const { return impl_->steps; }
double System::time_step_s() const { return impl_->dt; }
std::size_t System::body_count() const { return impl_->bodies.size(); }
std::size_t System::sphere_count() const { return impl_->spheres.size(); }
bool System::has_body(BodyId id) const { return id < impl_->body_index.size() && impl_->body_index[id] != kNoBody; }

BodyState System::body(BodyId id) const {
  const std::size_t b = impl_->index_of(id);
  const Bodies& B = impl_->bodies;
  return {B.tag[b], B.x[b], B.v[b], B.w[b], B.q[b], B.mass[b], static_cast<int>(B.sphere_count[b])};
}

std::vector<BodyState> System::bodies() const {
  const Bodies& B = impl_->bodies;
  std::vector<BodyState> out;
  out.reserve(B.size());
  for (std::size_t b = 0; b < B.size(); ++b)
    out.push_back({B.tag[b], B.x[b], B.v[b], B.w[b], B.q[b], B.mass[b], static_cast<int>(B.sphere_count[b])});
  return out;
}

Vec3 System::position(BodyId id) const { return impl_->bodies.x[impl_->index_of(id)]; }
Vec3 System::velocity(BodyId id) const { return impl_->bodies.v[impl_->index_of(id)]; }
Vec3 System::angular_velocity(BodyId id) const { return impl_->bodies.w[impl_->index_of(id)]; }
Quat System::orientation(BodyId id) const { return impl_->bodies.q[impl_->index_of(id)]; }
Vec3 System::contact_force(BodyId id) const { return impl_->bodies.force[impl_->index_of(id)]; }

std::span<const Vec3> System::sphere_positions() const { return impl_->spheres.x; }
std::span<const double> System::sphere_radii() const { return impl_->spheres.radius; }
std::span<const std::uint16_t> System::sphere_materials() const { return impl_->spheres.material; }
std::vector<Vec3> System::sphere_velocities() const {
  const Spheres& S = impl_->spheres;
  const Bodies& B = impl_->bodies;
  std::vector<Vec3> v(S.size());
  for (std::size_t i = 0; i < S.size(); ++i) v[i] = B.v[S.body[i]] + B.w[S.body[i]].cross(S.lever[i]);
  return v;
}
std::vector<BodyId> System::sphere_bodies() const {
  std::vector<BodyId> out;
  for (std::uint32_t b : impl_->spheres.body) out.push_back(impl_->bodies.tag[b]);
  return out;
}

double System::kinetic_energy_J() const {
  const Bodies& B = impl_->bodies;
  double e = 0;
  for (std::size_t b = 0; b < B.size(); ++b) {
    e += 0.5 * B.mass[b] * B.v[b].squaredNorm();
    e += 0.5 * B.w[b].dot(world_inertia(B.q[b], B.inertia[b]) * B.w[b]);
  }
  return e;
}

double System::potential_energy_J() const {
  const Bodies& B = impl_->bodies;
  double e = 0;
  for (std::size_t b = 0; b < B.size(); ++b) e -= B.mass[b] * impl_->settings.gravity.dot(B.x[b]);
  return e;
}

double System::elastic_energy_J() const {
  const Impl& s = *impl_;
  // From the overlaps of the last step, with the current coefficients.
  std::vector<PairCoefficients> fresh;
  if (s.table_dirty) {
    Impl copy;
    copy.materials = s.materials;
    copy.interactions = s.interactions;
    copy.refresh_table();
    fresh = std::move(copy.table);
  }
  const std::vector<PairCoefficients>& table = s.table_dirty ? fresh : s.table;
  const Spheres& S = s.spheres;
  const Pairs& P = s.pairs;
  const SurfaceContacts& C = s.contacts;
  const std::size_t nm = s.materials.size();
  double e = 0;
  for (std::size_t i = 0; i + 1 < P.begin.size(); ++i)
    for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p) {
      if (!P.active[p]) continue;
      const std::uint32_t j = P.second[p];
      const double r_eff = S.radius[i] * S.radius[j] / (S.radius[i] + S.radius[j]);
      e += hertz_energy(table[S.material[i] * nm + S.material[j]], r_eff, P.overlap[p]);
    }
  for (std::size_t i = 0; i + 1 < C.begin.size(); ++i)
    for (std::uint32_t k = C.begin[i]; k < C.begin[i + 1]; ++k)
      if (C.active[k])
        e += hertz_energy(table[S.material[i] * nm + s.surfaces[C.surface[k]].material], S.radius[i], C.overlap[k]);
  return e;
}

std::size_t System::contact_count() const { return impl_->active_pairs; }
std::size_t System::surface_contact_count() const { return impl_->active_surface; }
double System::max_overlap_ratio() const { return impl_->max_overlap; }

double System::contact_time_step_s() const {
  const Impl& s = *impl_;
  if (!(s.max_tangential_rate > 0)) return std::numeric_limits<double>::infinity();
  // The most damped pair: damping = 2 sqrt(5/6) |beta| is twice a normal contact's damping ratio.
  double zeta_contact = 0;
  const std::size_t nm = s.materials.size();
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b)
      if (s.interactions[a][b] && a * nm + b < s.table.size()) zeta_contact = std::max(zeta_contact, 0.5 * s.table[a * nm + b].damping);
  constexpr double kMode = 7.5;  // system.hpp: 2.5 z St / m = 7.5 k for z = 6 equal free spheres
  const double zeta = zeta_contact * std::sqrt(kMode);
  const double omega = std::sqrt(kMode * s.max_tangential_rate);
  return 2 * (std::sqrt(1 + zeta * zeta) - zeta) / omega;
}
std::size_t System::neighbour_rebuilds() const { return impl_->rebuilds; }
std::size_t System::surface_count() const { return impl_->surfaces.size(); }
const std::string& System::surface_name(int s) const { return impl_->surfaces.at(s).name; }
const SurfaceLoad& System::surface_load(int s) const {
  impl_->refresh_surface_loads();
  return impl_->surfaces.at(s).load;
}
const TriangleMesh* System::mesh(int s) const {
  const Surface& f = impl_->surfaces.at(s);
  return f.is_mesh ? &f.mesh : nullptr;
}
Plane System::plane(int s) const {
  const Surface& f = impl_->surfaces.at(s);
  if (f.is_mesh) throw std::invalid_argument("surface " + std::to_string(s) + " is a mesh, not a plane");
  return f.plane;
}

}  // namespace draftlab::dem
