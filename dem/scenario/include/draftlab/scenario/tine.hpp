#pragma once
// A parametric ripper tine as a closed triangle surface: a flat blade of the given width and
// thickness whose working face makes the rake angle with the horizontal over its whole length
// (thesis 4.2.1: 5 cm wide tines at rake 30, 45, 60 and 75 deg), and a vertical shank rising from
// the blade's top. The blade is long enough to reach above the soil at the deepest working depth,
// so in the soil the tool is all raked blade, as the thesis's tines (Figure 4.7) are.
//
// Frame: x is the direction of travel, y lateral, z up. The tip's leading lower edge is at the
// origin; the blade rises backwards from it (towards -x) along (-cos rake, 0, sin rake), so the
// working face looks forward and up, as in McKyes's tine (rake measured from the horizontal in
// the direction of travel). Triangles are counter-clockwise seen from outside.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace draftlab::scenario {

struct TineGeometry {
  double width_m = 0.05;         // across the direction of travel
  double rake_deg = 45;          // working face against the horizontal, 0 < rake <= 90
  double thickness_m = 0.012;    // of the blade and of the shank
  double blade_length_m = 0.12;  // along the face, from the tip up
  double shank_height_m = 0.5;   // vertical, from the blade's top up
  // Only the half y >= 0 (the tine cut at its mid-plane, for a bin simulated by symmetry).
  bool half = false;
};

// The same layout as the DEM engine's TriangleMesh (vertices, counter-clockwise index triples),
// with a part name per triangle ("blade", "shank"; forces are reported per part).
struct Triangles {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::string> part;  // one per triangle; empty: one unnamed part
};

// Throws draftlab::InputError naming the field for a width, thickness or length <= 0 or a rake
// outside (0, 90].
Triangles make_tine(const TineGeometry& g);

// Vertical extent of the blade's working face, tip to top (blade_length sin rake).
double blade_height_m(const TineGeometry& g);

// Signed distance from p to the tine's solid (negative inside), in the tine's frame: the
// smaller of the distances to the blade's and the shank's boxes.
double tine_distance_m(const TineGeometry& g, const Eigen::Vector3d& p);

// Enclosed volume by the divergence theorem (sum of signed tetrahedra); for the tine, the
// blade and shank volumes added (they overlap at the joint).
double enclosed_volume_m3(const Triangles& t);

// The thesis's four tines (rake 30, 45, 60, 75 deg; thesis 4.2.1 gives width 5 cm and the rake
// only): the blade raked over `blade_height_m` of height (the deepest working depth and the soil
// heaped over it), thickness 12 mm, then a vertical shank of `shank_height_m`. The thickness and
// heights are this project's assumptions (docs/reference/dem.md).
TineGeometry thesis_tine(double rake_deg, double width_m = 0.05, double blade_height_m = 0.5,
                         double shank_height_m = 0.15, double thickness_m = 0.012);

// What a surface check found: edges used by one triangle only (holes), edges used by more than two
// or twice in the same direction (not a consistently oriented 2-manifold), the bounding box.
struct SurfaceCheck {
  long open_edges = 0;
  long bad_edges = 0;
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
  double volume_m3 = 0;
};
SurfaceCheck check_surface(const std::vector<Eigen::Vector3d>& vertices,
                           const std::vector<std::array<int, 3>>& triangles);

// Refuses (InputError naming `file` and field "--tine-stl") a tine surface that is not closed
// (open or non-manifold edges counted), is turned inside out, or whose size says it is not in
// metres: a tine is between 2 cm and 3 m across (a 5 cm tine drawn in millimetres is 50 "m").
void require_closed_tine_in_metres(const std::vector<Eigen::Vector3d>& vertices,
                                   const std::vector<std::array<int, 3>>& triangles, const std::string& file);

}  // namespace draftlab::scenario
