#pragma once
// A parametric ripper tine as a closed triangle surface: a flat blade of the given width and
// thickness whose working face makes the rake angle with the horizontal (thesis 4.2.1: 5 cm
// wide tines at rake 30, 45, 60 and 75 deg), and a vertical shank rising from the blade's top.
//
// Frame: x is the direction of travel, y lateral, z up. The tip's leading lower edge is at the
// origin; the blade rises backwards from it (towards -x) along (-cos rake, 0, sin rake), so the
// working face looks forward and up, as in McKyes's tine (rake measured from the horizontal in
// the direction of travel). Triangles are counter-clockwise seen from outside.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace draftlab::scenario {

struct TineGeometry {
  double width_m = 0.05;         // across the direction of travel
  double rake_deg = 45;          // working face against the horizontal, 0 < rake <= 90
  double thickness_m = 0.012;    // of the blade and of the shank
  double blade_length_m = 0.12;  // along the face, from the tip up
  double shank_height_m = 0.5;   // vertical, from the blade's top up
};

// The same layout as the DEM engine's TriangleMesh (vertices, counter-clockwise index triples).
struct Triangles {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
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

}  // namespace draftlab::scenario
