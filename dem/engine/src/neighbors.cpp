// Contact detection: a uniform cell grid over the particles' bounding box, bodies reordered by
// cell for locality, a half Verlet list of sphere pairs within contact range plus a skin, and the
// sphere-surface candidates. Contact history is carried across rebuilds keyed by the stable
// sphere tags, so reordering never loses it.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>
#include <sstream>

#include "draftlab/dem/contact/model.hpp"
#include "draftlab/core/error.hpp"
#include "system_impl.hpp"

namespace draftlab::dem {
namespace {

struct Grid {
  Vec3 lo;
  double cell = 1;
  long nx = 1, ny = 1, nz = 1;
  long cell_of(const Vec3& x) const {
    const long i = std::clamp(static_cast<long>((x.x() - lo.x()) / cell), 0L, nx - 1);
    const long j = std::clamp(static_cast<long>((x.y() - lo.y()) / cell), 0L, ny - 1);
    const long k = std::clamp(static_cast<long>((x.z() - lo.z()) / cell), 0L, nz - 1);
    return (k * ny + j) * nx + i;
  }
  long count() const { return nx * ny * nz; }
  // Position along a curve that bisects the box along its longest remaining side, over and over
  // (a k-d order of the cells): any run of it is a compact lump of the box, and the first cuts,
  // where the threads' shares meet, go mid-box across the longest side, so few pairs cross
  // between threads. The Z-order curve it replaces cut at the top bit of the cell index (not
  // mid-box) and took the axes in turn whatever their lengths; the 4,787-sphere bench bed on 2
  // threads went from 17.2e6 to 19.4e6 particle-steps/s with this curve (A/B runs, docs/studies/2026-12-12-dem-step-profile-and-two-threads.md).
  // How many bits each axis's cell index needs.
  std::array<int, 3> index_bits() const {
    auto width = [](long n) { return static_cast<int>(std::bit_width(static_cast<std::uint64_t>(n - 1))); };
    return {width(nx), width(ny), width(nz)};
  }
  // The axis each bit of the key cuts, top bit first: the longest remaining side (the same for
  // every body, so made once per grid).
  std::vector<int> curve_axes() const {
    std::array<int, 3> bits = index_bits();
    double extent[3] = {static_cast<double>(nx), static_cast<double>(ny), static_cast<double>(nz)};
    std::vector<int> axes;
    for (int left = bits[0] + bits[1] + bits[2]; left > 0; --left) {
      int a = -1;
      for (int k = 0; k < 3; ++k)
        if (bits[k] > 0 && (a < 0 || extent[k] > extent[a])) a = k;
      --bits[a];
      extent[a] /= 2;
      axes.push_back(a);
    }
    return axes;
  }
  std::uint64_t curve_key(const Vec3& x, const std::vector<int>& axes) const {
    const long c = cell_of(x);
    const long index[3] = {c % nx, (c / nx) % ny, c / (nx * ny)};
    const long n[3] = {nx, ny, nz};
    std::array<int, 3> bits = index_bits();
    std::uint64_t scaled[3];  // the cell index stretched to 2^bits, so the first cut is mid-box
    for (int a = 0; a < 3; ++a)
      scaled[a] = (static_cast<std::uint64_t>(index[a]) << bits[a]) / static_cast<std::uint64_t>(n[a]);
    std::uint64_t key = 0;
    for (const int a : axes) key = key << 1 | ((scaled[a] >> --bits[a]) & 1u);
    return key;
  }
};

Grid make_grid(const std::vector<Vec3>& x, double cell) {
  Grid g;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (x.empty()) lo = hi = Vec3::Zero();
  g.lo = lo;
  // No spheres, no contact range (an empty bin before its first particles): any cell will do,
  // where a zero one would divide by zero.
  g.cell = cell > 0 ? cell : 1.0;
  // A few particles flung far away must not blow up the grid: coarsen until it is at most ~4 cells
  // per particle (a coarse grid is slower, never wrong).
  const double limit = 4.0 * static_cast<double>(std::max<std::size_t>(x.size(), 64));
  for (;;) {
    g.nx = static_cast<long>((hi.x() - lo.x()) / g.cell) + 1;
    g.ny = static_cast<long>((hi.y() - lo.y()) / g.cell) + 1;
    g.nz = static_cast<long>((hi.z() - lo.z()) / g.cell) + 1;
    if (static_cast<double>(g.nx) * g.ny * g.nz <= limit) break;
    g.cell *= 1.5;
  }
  return g;
}

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

using SavedContact = System::Impl::SavedContact;

const SavedContact* find(const std::vector<SavedContact>& v, std::uint64_t hi, std::uint64_t lo) {
  SavedContact probe{hi, lo, {}};
  auto it = std::lower_bound(v.begin(), v.end(), probe);
  if (it == v.end() || it->key_hi != hi || it->key_lo != lo) return nullptr;
  return &*it;
}

// The spheres binned by cell (counting sort), and the walk over a sphere's 27 neighbour cells.
struct Bins {
  const Grid& grid;
  std::vector<long> cell_of;
  std::vector<std::uint32_t> cell_start, cell_items;
  Bins(const Grid& g, const std::vector<Vec3>& x) : grid(g), cell_of(x.size()), cell_start(g.count() + 1, 0), cell_items(x.size()) {
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) cell_start[(cell_of[i] = grid.cell_of(x[i])) + 1]++;
    for (long c = 0; c < grid.count(); ++c) cell_start[c + 1] += cell_start[c];
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  template <class Visit>
  void for_each_near(std::size_t i, Visit&& visit) const {
    const long c = cell_of[i];
    const long ci = c % grid.nx, cj = (c / grid.nx) % grid.ny, ck = c / (grid.nx * grid.ny);
    for (long dk = -1; dk <= 1; ++dk) {
      const long k = ck + dk;
      if (k < 0 || k >= grid.nz) continue;
      for (long dj = -1; dj <= 1; ++dj) {
        const long j = cj + dj;
        if (j < 0 || j >= grid.ny) continue;
        for (long di = -1; di <= 1; ++di) {
          const long ii = ci + di;
          if (ii < 0 || ii >= grid.nx) continue;
          const long cc = (k * grid.ny + j) * grid.nx + ii;
          for (std::uint32_t q = cell_start[cc]; q < cell_start[cc + 1]; ++q) visit(cell_items[q]);
        }
      }
    }
  }
};

}  // namespace

bool System::Impl::needs_rebuild() const {
  if (lists_dirty) return true;
  const Spheres& S = spheres;
  const long n = static_cast<long>(S.size());
  double max2 = 0;
  // clang-format off
#pragma omp parallel for schedule(static) reduction(max : max2) num_threads(threads()) if (static_cast<long>(n) > settings.parallel_threshold)
  // clang-format on
  for (long i = 0; i < n; ++i) max2 = std::max(max2, (S.x[i] - S.x_at_build[i]).squaredNorm());
  if (!(max2 >= 0) || !std::isfinite(max2)) {
    std::ostringstream m;
    m << "step " << steps << " (t = " << time << " s): a sphere position is no longer a finite number";
    throw InstabilityError(m.str());
  }
  const double d = std::sqrt(max2);
  double surface = 0;
  for (const auto& s : surfaces) surface = std::max(surface, s.moved_since_build);
  return 2 * d > skin || d + surface > skin;
}

// Keyed by tags, so it outlives a reordering or a removal of spheres; read from the lists as they
// were built, so it must be taken while the spheres are those the lists were built over.
System::Impl::ContactHistory System::Impl::saved_history() const {
  const Spheres& S = spheres;
  const Pairs& P = pairs;
  const SurfaceContacts& C = contacts;
  ContactHistory h;
  for (std::size_t i = 0; i + 1 < P.begin.size(); ++i)
    for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p) {
      const HistoryRow row = P.row(p);
      if (!row.any()) continue;
      const std::uint32_t ta = S.tag[i], tb = S.tag[P.second[p]];
      const double sign = ta < tb ? 1.0 : -1.0;  // stored as seen from the smaller tag
      h.pairs.push_back({pair_key(ta, tb), 0, row.seen_with_sign(sign)});
    }
  for (std::size_t i = 0; i + 1 < C.begin.size(); ++i)
    for (std::uint32_t k = C.begin[i]; k < C.begin[i + 1]; ++k)
      if (const HistoryRow row = C.row(k); row.any())
        h.surfaces.push_back({S.tag[i], (static_cast<std::uint64_t>(C.surface[k]) << 32) | C.element[k], row});
  std::sort(h.pairs.begin(), h.pairs.end());
  std::sort(h.surfaces.begin(), h.surfaces.end());
  return h;
}

void System::Impl::rebuild() { rebuild(saved_history()); }

// The contact range beyond touching: the largest reach of any pair's laws at the largest sphere.
double System::Impl::contact_range(double r_max) const {
  double out = 0;
  const std::size_t nm = materials.size();
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) out = std::max(out, contact::reach(table[a * nm + b], r_max));  // grows with R*
  return out;
}

namespace {

// Bodies follow a k-d curve through the cells (Grid::curve_key): neighbours in any direction are
// near in memory, and a thread's range of bodies is a compact block of the bed. Spheres follow
// their bodies.
void reorder_bodies(System::Impl& s, const Grid& grid) {
  Bodies& B = s.bodies;
  Spheres& S = s.spheres;
  std::vector<std::uint64_t> cell(B.size());
  const std::vector<int> axes = grid.curve_axes();
  for (std::size_t b = 0; b < B.size(); ++b) cell[b] = grid.curve_key(B.x[b], axes);
  std::vector<std::uint32_t> order(B.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b]; });
  std::vector<std::uint32_t> sphere_order;
  sphere_order.reserve(S.size());
  for (std::uint32_t b : order)
    for (std::uint32_t k = 0; k < B.sphere_count[b]; ++k) sphere_order.push_back(B.sphere_begin[b] + k);
  B.for_each_column([&](auto& v) { select_rows(v, order); });
  S.for_each_column([&](auto& v) { select_rows(v, sphere_order); });
  renumber_spheres(B, S);
  for (std::size_t b = 0; b < B.size(); ++b) s.body_index[B.tag[b]] = static_cast<std::uint32_t>(b);
  S.x_at_build = S.x;
}

// Half pair list: count, prefix sum, fill; each sphere's list is ordered by its own content, so
// the list does not depend on the number of threads. Then its reverse list, and the history of
// the pairs that had one.
void build_pairs(System::Impl& s, const Bins& bins, double reach, const std::vector<SavedContact>& saved) {
  const Spheres& S = s.spheres;
  Pairs& P = s.pairs;
  const std::size_t n = S.size();
  const long ln = static_cast<long>(n);
  std::vector<std::uint32_t> counts(n + 1, 0);
  auto near = [&](std::size_t i, std::uint32_t j) {
    if (j <= i || S.body[j] == S.body[i]) return false;
    const double r = S.radius[i] + S.radius[j] + reach;
    return (S.x[i] - S.x[j]).squaredNorm() < r * r;
  };
  // clang-format off
#pragma omp parallel for schedule(static) num_threads(s.threads()) if (static_cast<long>(n) > s.settings.parallel_threshold)
  // clang-format on
  for (long i = 0; i < ln; ++i) {
    std::uint32_t c = 0;
    bins.for_each_near(i, [&](std::uint32_t j) { c += near(i, j); });
    counts[i + 1] = c;
  }
  P.begin.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) P.begin[i + 1] = P.begin[i] + counts[i + 1];
  const std::size_t np = P.begin[n];
  P.second.assign(np, 0);
  // clang-format off
#pragma omp parallel for schedule(static) num_threads(s.threads()) if (static_cast<long>(n) > s.settings.parallel_threshold)
  // clang-format on
  for (long i = 0; i < ln; ++i) {
    std::uint32_t at = P.begin[i];
    bins.for_each_near(i, [&](std::uint32_t j) {
      if (near(i, j)) P.second[at++] = j;
    });
    // Pairs that touch now first (then by index): between rebuilds few pairs change state, so
    // the force pass's touching test branches the same way along a run of pairs and the
    // processor predicts it (in index order, touching and not alternate at random).
    const auto first = P.second.begin() + P.begin[i], last = P.second.begin() + at;
    std::sort(first, last);
    std::stable_partition(first, last, [&](std::uint32_t j) {
      const double r = S.radius[i] + S.radius[j];
      return (S.x[i] - S.x[j]).squaredNorm() <= r * r;
    });
  }
  P.rev_begin.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) P.rev_begin[P.second[p] + 1]++;
  for (std::size_t i = 0; i < n; ++i) P.rev_begin[i + 1] += P.rev_begin[i];
  P.rev_pair.assign(np, 0);
  {
    std::vector<std::uint32_t> fill(P.rev_begin.begin(), P.rev_begin.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p) P.rev_pair[fill[P.second[p]]++] = p;
  }
  P.clear_history(np);
  P.active.assign(np, 0);
  P.overlap.assign(np, 0.0);
  if (!saved.empty())
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p) {
        const std::uint32_t ta = S.tag[i], tb = S.tag[P.second[p]];
        if (const SavedContact* h = find(saved, pair_key(ta, tb), 0))
          P.set_row(p, h->history.seen_with_sign(ta < tb ? 1.0 : -1.0));
      }
}

// Sphere-surface candidates within reach, sorted by (sphere, surface, element), and the history of
// those that had one.
void build_surface_contacts(System::Impl& s, const Bins& bins, double r_max, double reach,
                            const std::vector<SavedContact>& saved) {
  const Spheres& S = s.spheres;
  SurfaceContacts& C = s.contacts;
  const Grid& grid = bins.grid;
  const std::size_t n = S.size();
  struct Candidate {
    std::uint32_t sphere, surface, element;
    bool operator<(const Candidate& o) const {
      if (sphere != o.sphere) return sphere < o.sphere;
      if (surface != o.surface) return surface < o.surface;
      return element < o.element;
    }
  };
  std::vector<Candidate> cand;
  for (std::size_t f = 0; f < s.surfaces.size(); ++f) {
    Surface& sf = s.surfaces[f];
    sf.moved_since_build = 0;
    if (!sf.is_mesh) {
      for (std::size_t i = 0; i < n; ++i)
        if ((S.x[i] - sf.plane.point).dot(sf.plane.normal) < S.radius[i] + reach)
          cand.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(f), 0});
      continue;
    }
    for (std::size_t t = 0; t < sf.mesh.triangles.size(); ++t) {
      const auto& tri = sf.mesh.triangles[t];
      const Vec3 &a = sf.mesh.vertices[tri[0]], &b = sf.mesh.vertices[tri[1]], &c = sf.mesh.vertices[tri[2]];
      const Vec3 lo = a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(r_max + reach);
      const Vec3 hi = a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(r_max + reach);
      auto idx = [&](double v, double o, long nmax) {
        return std::clamp(static_cast<long>(std::floor((v - o) / grid.cell)), 0L, nmax - 1);
      };
      const Vec3 gmax = grid.lo + Vec3(grid.nx, grid.ny, grid.nz) * grid.cell;
      if ((hi.array() < grid.lo.array() - grid.cell).any() || (lo.array() > gmax.array() + grid.cell).any())
        continue;
      const long i0 = idx(lo.x(), grid.lo.x(), grid.nx), i1 = idx(hi.x(), grid.lo.x(), grid.nx);
      const long j0 = idx(lo.y(), grid.lo.y(), grid.ny), j1 = idx(hi.y(), grid.lo.y(), grid.ny);
      const long k0 = idx(lo.z(), grid.lo.z(), grid.nz), k1 = idx(hi.z(), grid.lo.z(), grid.nz);
      for (long k = k0; k <= k1; ++k)
        for (long j = j0; j <= j1; ++j)
          for (long i = i0; i <= i1; ++i) {
            const long cc = (k * grid.ny + j) * grid.nx + i;
            for (std::uint32_t q = bins.cell_start[cc]; q < bins.cell_start[cc + 1]; ++q) {
              const std::uint32_t sp = bins.cell_items[q];
              const Vec3 cp = closest_point_on_triangle(S.x[sp], a, b, c).point;
              const double r = S.radius[sp] + reach;
              if ((S.x[sp] - cp).squaredNorm() < r * r)
                cand.push_back({sp, static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(t)});
            }
          }
    }
  }
  std::sort(cand.begin(), cand.end());
  const std::size_t nc = cand.size();
  C.begin.assign(n + 1, 0);
  C.surface.resize(nc);
  C.element.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    C.begin[cand[k].sphere + 1]++;
    C.surface[k] = cand[k].surface;
    C.element[k] = cand[k].element;
  }
  for (std::size_t i = 0; i < n; ++i) C.begin[i + 1] += C.begin[i];
  C.clear_history(nc);
  C.active.assign(nc, 0);
  C.force.assign(nc, Vec3::Zero());
  C.torque.assign(nc, Vec3::Zero());
  C.point.assign(nc, Vec3::Zero());
  C.closest.assign(nc, Vec3::Zero());
  C.feature.assign(nc, 0);
  C.overlap.assign(nc, 0.0);
  if (!saved.empty())
    for (std::size_t k = 0; k < nc; ++k) {
      const std::uint64_t lo = (static_cast<std::uint64_t>(C.surface[k]) << 32) | C.element[k];
      if (const SavedContact* h = find(saved, S.tag[cand[k].sphere], lo)) C.set_row(k, h->history);
    }
}

}  // namespace

// The steps of a list build: the range, the bodies reordered along the cells, the spheres binned,
// the pair list and the surface candidates (each carrying over the history it had), the blocks.
// Every pair of materials that can touch (sphere-sphere, sphere-surface) needs an interaction: an
// unset one would read zero stiffness from the table and let the spheres pass through.
void System::Impl::require_interactions() const {
  const std::size_t n = materials.size();
  std::vector<char> sphere_material(n, 0);
  for (auto m : spheres.material) sphere_material[m] = 1;
  auto require = [&](std::size_t a, std::size_t b) {
    if (!interactions[a][b])
      throw InputError({.field = "interaction"}, "no interaction set between materials '" + materials[a].name +
                                                     "' and '" + materials[b].name + "', which can touch");
  };
  for (std::size_t a = 0; a < n; ++a) {
    if (!sphere_material[a]) continue;
    for (std::size_t b = a; b < n; ++b)
      if (sphere_material[b]) require(a, b);
    for (const auto& surface : surfaces) require(a, static_cast<std::size_t>(surface.material));
  }
}

void System::Impl::rebuild(ContactHistory history) {
  ++rebuilds;
  require_interactions();
  double r_max = 0;
  for (double r : spheres.radius) r_max = std::max(r_max, r);
  skin = settings.skin_m > 0 ? settings.skin_m : 0.5 * r_max;
  range = contact_range(r_max);
  const double reach = skin + range;
  reorder_bodies(*this, make_grid(bodies.x, 2 * r_max + reach));
  const Grid grid = make_grid(spheres.x, 2 * r_max + reach);
  const Bins bins(grid, spheres.x);
  build_pairs(*this, bins, reach, history.pairs);
  build_surface_contacts(*this, bins, r_max, reach, history.surfaces);
  pairs.reset_scratch(contacts.begin, settings.parallel_threshold);
  lists_dirty = false;
}

void Pairs::reset_scratch(const std::vector<std::uint32_t>& surface_begin, long parallel_threshold) {
  const std::size_t n = begin.empty() ? 0 : begin.size() - 1;
  // About 1024 spheres a block (at least two blocks), a power of two of them so that 2, 4, ...
  // threads get equal shares; one block when the system is too small to run in parallel. Larger
  // blocks leave fewer pairs crossing (measured: 1024 against 256 spheres, 2-8 % less CPU time on
  // the benchmark bed) but cap the threads one pass can use at the number of blocks.
  std::size_t nb = 1;
  if (static_cast<long>(n) > parallel_threshold)
    nb = std::bit_floor(std::clamp<std::size_t>(n / 1024, 2, 4096));
  // Equal work: a sphere costs one unit, a listed pair one more, a surface candidate two.
  const bool have_surfaces = surface_begin.size() == n + 1;
  auto cost = [&](std::size_t i) {
    return static_cast<double>(i) + begin[i] + (have_surfaces ? 2.0 * surface_begin[i] : 0.0);
  };
  block_begin.assign(nb + 1, static_cast<std::uint32_t>(n));
  block_begin[0] = 0;
  if (n > 0) {
    const double total = cost(n);
    std::size_t i = 0;
    for (std::size_t k = 1; k < nb; ++k) {
      const double target = total * static_cast<double>(k) / static_cast<double>(nb);
      while (i < n && cost(i) < target) ++i;
      block_begin[k] = static_cast<std::uint32_t>(i);
    }
  }
  largest_block = 0;
  for (std::size_t k = 0; k < nb; ++k)
    largest_block = std::max(largest_block, block_begin[k + 1] - block_begin[k]);
  // The crossing pairs' slots: numbered along the reverse list (by second sphere).
  std::vector<std::uint32_t> block_end_of(n);
  for (std::size_t k = 0; k < nb; ++k)
    for (std::uint32_t i = block_begin[k]; i < block_begin[k + 1]; ++i) block_end_of[i] = block_begin[k + 1];
  std::vector<std::uint32_t> first(second.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t p = begin[i]; p < begin[i + 1]; ++p) first[p] = static_cast<std::uint32_t>(i);
  cross_slot.assign(second.size(), kNotCrossing);
  cross_rev_begin.assign(n + 1, 0);
  std::uint32_t slots = 0;
  for (std::size_t j = 0; j < n && rev_begin.size() == n + 1; ++j) {
    for (std::uint32_t r = rev_begin[j]; r < rev_begin[j + 1]; ++r) {
      const std::uint32_t p = rev_pair[r];
      if (second[p] >= block_end_of[first[p]]) cross_slot[p] = slots++;
    }
    cross_rev_begin[j + 1] = slots;
  }
  reaction.assign(slots, Reaction{Vec3::Zero(), Vec3::Zero()});
}

}  // namespace draftlab::dem
