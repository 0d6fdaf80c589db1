#pragma once
// The angle of repose measured from a settled heap, as a protractor would but without one: the
// heap's top surface is sampled in several azimuthal sectors around the apex, and in each a
// straight line is fitted by least squares to the flank (the surface between the rounded top and
// the toe); the angle is atan of the fitted slope. Mean and spread over the azimuths are reported.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

namespace draftlab::scenario {

// Which part of each sector's surface is the flank.
enum class Flank {
  // Every radial bin whose surface lies between flank_low and flank_high of the heap's height.
  // On a flat-topped heap (a mesa, what a cohesive column slumps into) this takes in the edge of
  // the plateau and reads the angle low.
  height_band,
  // From the toe (the outermost bin above flank_low of the sector's own height) inwards, up to
  // the first bin above flank_high of it: the slope a protractor held to the heap's side reads,
  // on a cone and on a mesa alike.
  from_toe,
};

struct HeapAngleOptions {
  Flank flank = Flank::height_band;
  int azimuths = 8;                 // sectors around the apex
  double radial_bin_m = 0;          // 0: one mean sphere diameter
  double base_z_m = 0;              // height of the plate the heap stands on
  // The flank fitted: surface heights between these fractions of the heap's height above the base.
  double flank_low = 0.15;
  double flank_high = 0.85;
  // Spheres farther than this from the apex (in plan) are ignored, e.g. those rolled off the plate.
  std::optional<double> max_radius_m;
  std::optional<Eigen::Vector2d> apex_xy;  // default: the centroid in plan of the spheres
};

struct HeapAngle {
  double mean_deg = 0;
  double spread_deg = 0;  // sample standard deviation over the azimuths that gave a fit
  std::vector<double> per_azimuth_deg;
  double height_m = 0;    // top of the heap above the base
  Eigen::Vector2d apex_xy = Eigen::Vector2d::Zero();
  int fitted_azimuths = 0;
};

// Throws std::invalid_argument when sizes differ or nothing can be fitted in any azimuth.
// A heap that spread into a single layer gives an angle near zero (its flank is flat).
HeapAngle measure_heap_angle(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                             const HeapAngleOptions& options = {});

}  // namespace draftlab::scenario
