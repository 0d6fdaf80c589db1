#pragma once
// ParaView output: legacy VTK POLYDATA frames (spheres as points with radius and velocity,
// meshes as triangles with per-triangle force) and a .pvd index of the frames in time.
#include <filesystem>
#include <string>
#include <vector>

#include "draftlab/dem/system.hpp"

namespace draftlab::dem::io {

void write_particles_vtk(const System& s, const std::filesystem::path& file);
void write_mesh_vtk(const System& s, int surface, const std::filesystem::path& file);

// Writes frames into a folder and keeps its index: DIR/particles_000001.vtk, DIR/<mesh>_000001.vtk
// and DIR/particles.pvd (plus DIR/<mesh>.pvd), rewritten after each frame so it is always valid.
class FrameWriter {
 public:
  explicit FrameWriter(std::filesystem::path dir);
  void write(const System& s);
  int frames() const { return static_cast<int>(times_.size()); }

 private:
  std::filesystem::path dir_;
  std::vector<double> times_;
  std::vector<std::string> mesh_names_;
};

}  // namespace draftlab::dem::io
