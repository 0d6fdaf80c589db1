#include "draftlab/scenario/heap_angle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace draftlab::scenario {
namespace {

struct Sample {
  double r, z;
};

// Least-squares slope dz/dr; nullopt with fewer than three points or no radial spread.
std::optional<double> fitted_slope(const std::vector<Sample>& s) {
  if (s.size() < 3) return std::nullopt;
  double mr = 0, mz = 0;
  for (const Sample& p : s) {
    mr += p.r;
    mz += p.z;
  }
  mr /= static_cast<double>(s.size());
  mz /= static_cast<double>(s.size());
  double srr = 0, srz = 0;
  for (const Sample& p : s) {
    srr += (p.r - mr) * (p.r - mr);
    srz += (p.r - mr) * (p.z - mz);
  }
  if (srr <= 0) return std::nullopt;
  return srz / srr;
}

// The surface samples of one sector that make its flank (HeapAngleOptions::flank).
std::vector<Sample> flank_of(const std::vector<double>& sector, double bin, const HeapAngleOptions& o,
                             double heap_height_m) {
  std::vector<Sample> flank;
  const int bins = static_cast<int>(sector.size());
  auto sample = [&](int b) { return Sample{(b + 0.5) * bin, sector[static_cast<std::size_t>(b)]}; };
  if (o.flank == Flank::height_band) {
    const double z_lo = o.base_z_m + o.flank_low * heap_height_m;
    const double z_hi = o.base_z_m + o.flank_high * heap_height_m;
    for (int b = 0; b < bins; ++b)
      if (const Sample s = sample(b); s.z >= z_lo && s.z <= z_hi) flank.push_back(s);
    return flank;
  }
  double top = o.base_z_m;
  for (double t : sector) top = std::max(top, t);
  const double z_lo = o.base_z_m + o.flank_low * (top - o.base_z_m);
  const double z_hi = o.base_z_m + o.flank_high * (top - o.base_z_m);
  int b = bins - 1;
  while (b >= 0 && sector[static_cast<std::size_t>(b)] < z_lo) --b;  // out to the toe
  for (; b >= 0 && sector[static_cast<std::size_t>(b)] <= z_hi; --b)
    if (sector[static_cast<std::size_t>(b)] >= z_lo) flank.push_back(sample(b));  // a gap or dip is skipped
  return flank;
}

}  // namespace

HeapAngle measure_heap_angle(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                             const HeapAngleOptions& o) {
  if (centres.size() != radii.size()) throw std::invalid_argument("centres and radii differ in length");
  if (centres.empty()) throw std::invalid_argument("no spheres to measure a heap from");
  if (o.azimuths < 1) throw std::invalid_argument("at least one azimuth is needed");
  HeapAngle out;
  if (o.apex_xy) {
    out.apex_xy = *o.apex_xy;
  } else {
    for (const auto& c : centres) out.apex_xy += c.head<2>();
    out.apex_xy /= static_cast<double>(centres.size());
  }
  double mean_radius = 0;
  for (double r : radii) mean_radius += r;
  mean_radius /= static_cast<double>(radii.size());
  const double bin = o.radial_bin_m > 0 ? o.radial_bin_m : 2 * mean_radius;
  const double max_r = o.max_radius_m.value_or(std::numeric_limits<double>::infinity());

  // Top surface per (sector, radial bin): the highest sphere top found there.
  double reach = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double r = (centres[i].head<2>() - out.apex_xy).norm();
    if (r <= max_r) reach = std::max(reach, r);
  }
  const int bins = static_cast<int>(reach / bin) + 1;
  std::vector<std::vector<double>> top(static_cast<std::size_t>(o.azimuths),
                                       std::vector<double>(static_cast<std::size_t>(bins), -1e300));
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Eigen::Vector2d d = centres[i].head<2>() - out.apex_xy;
    const double r = d.norm();
    if (r > max_r) continue;
    double phi = std::atan2(d.y(), d.x());
    if (phi < 0) phi += 2 * std::numbers::pi;
    const int sector = std::min(o.azimuths - 1, static_cast<int>(phi / (2 * std::numbers::pi) * o.azimuths));
    const int b = std::min(bins - 1, static_cast<int>(r / bin));
    double& t = top[static_cast<std::size_t>(sector)][static_cast<std::size_t>(b)];
    t = std::max(t, centres[i].z() + radii[i]);
  }
  for (const auto& sector : top)
    for (double t : sector) out.height_m = std::max(out.height_m, t - o.base_z_m);

  for (const auto& sector : top) {
    const auto slope = fitted_slope(flank_of(sector, bin, o, out.height_m));
    if (!slope) continue;
    // A flank rising outwards is not a heap's flank; it counts as flat rather than negative.
    out.per_azimuth_deg.push_back(std::atan(std::max(0.0, -*slope)) * 180.0 / std::numbers::pi);
  }
  out.fitted_azimuths = static_cast<int>(out.per_azimuth_deg.size());
  if (out.fitted_azimuths == 0) {
    // A single layer has no flank to fit: the surface is flat, the angle is zero.
    if (out.height_m <= 4 * mean_radius) {
      out.per_azimuth_deg.assign(static_cast<std::size_t>(o.azimuths), 0.0);
      out.fitted_azimuths = 0;
      return out;
    }
    throw std::invalid_argument("no heap flank could be fitted in any azimuth");
  }
  for (double a : out.per_azimuth_deg) out.mean_deg += a;
  out.mean_deg /= out.fitted_azimuths;
  if (out.fitted_azimuths > 1) {
    double ss = 0;
    for (double a : out.per_azimuth_deg) ss += (a - out.mean_deg) * (a - out.mean_deg);
    out.spread_deg = std::sqrt(ss / (out.fitted_azimuths - 1));
  }
  return out;
}

}  // namespace draftlab::scenario
