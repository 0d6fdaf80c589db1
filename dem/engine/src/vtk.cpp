#include "draftlab/dem/io/vtk.hpp"

#include <cstdio>
#include <fstream>

namespace draftlab::dem::io {
namespace {

std::ofstream open_or_throw(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out.precision(9);
  return out;
}

void write_pvd(const std::filesystem::path& file, const std::string& stem, const std::vector<double>& times) {
  std::ofstream out = open_or_throw(file);
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (std::size_t i = 0; i < times.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "_%06zu.vtk", i + 1);
    out << "<DataSet timestep=\"" << times[i] << "\" part=\"0\" file=\"" << stem << name << "\"/>\n";
  }
  out << "</Collection>\n</VTKFile>\n";
}

}  // namespace

void write_particles_vtk(const System& s, const std::filesystem::path& file) {
  std::ofstream out = open_or_throw(file);
  const auto x = s.sphere_positions();
  const auto r = s.sphere_radii();
  const auto v = s.sphere_velocities();
  const auto body = s.sphere_bodies();
  const std::size_t n = x.size();
  out << "# vtk DataFile Version 3.0\ndraftlab dem t=" << s.time_s() << "\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << n << " double\n";
  for (const Vec3& p : x) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (double ri : r) out << ri << '\n';
  out << "SCALARS body int 1\nLOOKUP_TABLE default\n";
  for (BodyId b : body) out << b << '\n';
  out << "VECTORS velocity double\n";
  for (const Vec3& p : v) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
}

void write_mesh_vtk(const System& s, int surface, const std::filesystem::path& file) {
  const TriangleMesh* m = s.mesh(surface);
  if (!m) throw std::invalid_argument("surface " + std::to_string(surface) + " is not a mesh");
  const SurfaceLoad& load = s.surface_load(surface);
  std::ofstream out = open_or_throw(file);
  out << "# vtk DataFile Version 3.0\ndraftlab dem mesh " << s.surface_name(surface) << " t=" << s.time_s()
      << "\nASCII\nDATASET POLYDATA\nPOINTS " << m->vertices.size() << " double\n";
  for (const Vec3& p : m->vertices) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "POLYGONS " << m->triangles.size() << ' ' << 4 * m->triangles.size() << '\n';
  for (const auto& t : m->triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  out << "CELL_DATA " << m->triangles.size() << "\nVECTORS force_N double\n";
  for (const Vec3& f : load.triangle_force) out << f.x() << ' ' << f.y() << ' ' << f.z() << '\n';
}

FrameWriter::FrameWriter(std::filesystem::path dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }

void FrameWriter::write(const System& s) {
  times_.push_back(s.time_s());
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_%06zu.vtk", times_.size());
  write_particles_vtk(s, dir_ / ("particles" + std::string(suffix)));
  write_pvd(dir_ / "particles.pvd", "particles", times_);
  for (std::size_t f = 0; f < s.surface_count(); ++f) {
    if (!s.mesh(static_cast<int>(f))) continue;
    const std::string stem = s.surface_name(static_cast<int>(f));
    write_mesh_vtk(s, static_cast<int>(f), dir_ / (stem + suffix));
    write_pvd(dir_ / (stem + ".pvd"), stem, times_);
  }
}

}  // namespace draftlab::dem::io
