#include <algorithm>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "system_impl.hpp"

namespace draftlab::dem {
namespace {

constexpr char kMagic[8] = {'D', 'L', 'D', 'E', 'M', 'C', 'K', '4'};

// The checkpoint's bytes, gathered in memory and written by core's write_file_replacing, so that a
// crash or a full disk never leaves half a checkpoint where a resume would read it.
class Writer {
 public:
  explicit Writer(const std::filesystem::path& f) : file_(f) {}
  template <class T>
  void pod(const T& v) {
    // Eigen's fixed-size vectors and quaternions are plain arrays of doubles in memory.
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  void finish() { write_file_replacing(file_, bytes_); }

 private:
  std::filesystem::path file_;
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::filesystem::path& f) : in_(f, std::ios::binary), file_(f.string()) {
    if (!in_) throw InputError({.file = file_}, "cannot open checkpoint");
  }
  template <class T>
  void pod(T& v) {
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) fail();
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (1ull << 34) / sizeof(T)) fail();
    v.resize(n);
    if (n) in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!in_) fail();
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (1u << 20)) fail();
    s.resize(n);
    in_.read(s.data(), static_cast<std::streamsize>(n));
    if (!in_) fail();
  }
  [[noreturn]] void fail() { throw InputError({.file = file_}, "checkpoint is truncated or corrupt"); }

 private:
  std::ifstream in_;
  std::string file_;
};

// One list of every field, used for both directions so that writing and reading cannot diverge.
template <class IO>
void fields(IO& io, System::Impl& s) {
  io.pod(s.settings);
  std::uint64_t nm = s.materials.size();
  io.pod(nm);
  s.materials.resize(nm);
  s.interactions.resize(nm);
  for (auto& m : s.materials) {
    io.str(m.name);
    io.pod(m.shear_modulus_Pa);
    io.pod(m.poisson_ratio);
    io.pod(m.density_kg_per_m3);
  }
  for (auto& row : s.interactions) {
    row.resize(nm);
    for (auto& in : row) {
      std::uint8_t has = in.has_value();
      io.pod(has);
      if (has) {
        if (!in) in = Interaction{};
        io.pod(*in);
      } else {
        in.reset();
      }
    }
  }
  auto column = [&](auto& v) { io.vec(v); };
  s.bodies.for_each_column(column);
  s.spheres.for_each_column(column);
  s.pairs.for_each_column(column);
  s.contacts.for_each_column(column);
  std::uint64_t ns = s.surfaces.size();
  io.pod(ns);
  s.surfaces.resize(ns);
  for (auto& f : s.surfaces) {
    io.str(f.name);
    io.pod(f.is_mesh), io.pod(f.material), io.pod(f.plane), io.pod(f.motion), io.pod(f.moved_since_build);
    io.vec(f.mesh.vertices), io.vec(f.mesh.triangles);
    io.pod(f.load.force), io.pod(f.load.torque), io.pod(f.load.contacts), io.vec(f.load.triangle_force);
  }
  io.vec(s.body_index);
  io.pod(s.next_body_tag), io.pod(s.next_sphere_tag), io.pod(s.dt), io.pod(s.time), io.pod(s.steps);
  io.pod(s.rebuilds), io.pod(s.lists_dirty), io.pod(s.forces_valid), io.pod(s.max_overlap), io.pod(s.max_tangential_rate);
  io.pod(s.active_pairs), io.pod(s.active_surface), io.pod(s.skin), io.pod(s.range);
}

}  // namespace

void System::write_checkpoint(const std::filesystem::path& file) const {
  impl_->refresh_surface_loads();
  Writer w(file);
  for (char c : kMagic) w.pod(c);
  fields(w, *impl_);
  w.finish();
}

System System::read_checkpoint(const std::filesystem::path& file) {
  Reader r(file);
  char magic[8];
  for (char& c : magic) r.pod(c);
  if (std::memcmp(magic, kMagic, 7) == 0 && magic[7] != kMagic[7])
    throw InputError({.file = file.string()}, std::string("a DEM checkpoint of format ") + magic[7] + ", this draftlab reads format " +
                                                  kMagic[7] + ": make it again");
  if (std::memcmp(magic, kMagic, 8) != 0) throw InputError({.file = file.string()}, "not a draftlab DEM checkpoint");
  System s;
  fields(r, *s.impl_);
  // The reactions are scratch that the force pass keeps at zero for inactive pairs; the lists
  // come back as written, so the next step continues exactly.
  const Pairs& q = s.impl_->pairs;
  if (q.rev_pair.size() != q.second.size()) r.fail();
  for (std::uint32_t p : q.rev_pair)
    if (p >= q.second.size()) r.fail();
  // The blocks are derived by walking the lists (which may predate bodies added since, when a
  // rebuild is pending): they must be well-formed CSR over the spheres they were built for.
  auto csr_ok = [](const std::vector<std::uint32_t>& begin, std::size_t items) {
    if (begin.empty()) return items == 0;
    return begin.front() == 0 && begin.back() == items && std::is_sorted(begin.begin(), begin.end());
  };
  if (!csr_ok(q.begin, q.second.size()) || !csr_ok(q.rev_begin, q.second.size()) || q.rev_begin.size() != q.begin.size() ||
      !csr_ok(s.impl_->contacts.begin, s.impl_->contacts.surface.size()))
    r.fail();
  for (std::uint32_t j : q.second)
    if (j + 1 >= q.begin.size()) r.fail();
  // Every column of a table as long as its table (the CSR offsets aside).
  const System::Impl& m = *s.impl_;
  bool same = true;
  auto rows = [&same](std::size_t n, const void* skip1 = nullptr, const void* skip2 = nullptr) {
    return [&same, n, skip1, skip2](const auto& v) {
      if (&v != skip1 && &v != skip2) same = same && v.size() == n;
    };
  };
  m.bodies.for_each_column(rows(m.bodies.size()));
  m.spheres.for_each_column(rows(m.spheres.size()));
  auto pair_rows = rows(q.second.size(), &q.begin, &q.rev_begin);
  Pairs::columns(q, pair_rows);
  auto contact_rows = rows(m.contacts.surface.size(), &m.contacts.begin);
  SurfaceContacts::columns(m.contacts, contact_rows);
  if (!same) r.fail();
  s.impl_->pairs.reset_scratch(s.impl_->contacts.begin, s.impl_->settings.parallel_threshold);
  s.impl_->table_dirty = true;
  return s;
}

}  // namespace draftlab::dem
