// repose_profile frames=DIR KEY=VALUE...
//
// What a repose heap really is, read from the ParaView frames a run wrote (repose_repeatability
// vtk=DIR, or ReposeOptions::vtk_dir): issue 7 asked whether the thesis-fidelity heap was a heap
// or a standing column, so this reads the spheres back instead of trusting the fitted angle.
// Prints, per frame, the fill's top, how many particles are still within the tube's radius and
// how fast they move; for the last frame the surface height against radius (8 azimuths, as the
// angle fit samples it), the particles per ring and the angle both ways the library fits it.
// Analysis only: it runs no simulation and computes every figure from the frames.
//
//   repose_profile frames=DIR [tube_mm=50] [fill_mm=150] [bin_mm=0 (one mean sphere diameter)]
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/scenario/heap_angle.hpp"
#include "key_value_args.hpp"

using namespace draftlab::scenario;
using draftlab::bench::number;
using draftlab::bench::parse_args;

namespace {

struct Frame {
  double time_s = 0;
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radius;
  std::vector<long> body;
  std::vector<double> speed_m_per_s;
};

// The legacy ASCII POLYDATA of dem::io::write_particles_vtk: points, then radius, body, velocity.
Frame read_frame(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  Frame f;
  std::string word;
  auto expect = [&](const std::string& w) {
    while (in >> word)
      if (word == w) return;
    throw std::runtime_error(file.string() + ": no '" + w + "'");
  };
  expect("dem");
  in >> word;  // "t=..."
  if (word.rfind("t=", 0) != 0) throw std::runtime_error(file.string() + ": no time");
  f.time_s = std::stod(word.substr(2));
  expect("POINTS");
  std::size_t n = 0;
  in >> n >> word;
  f.centre.resize(n);
  for (auto& c : f.centre) in >> c.x() >> c.y() >> c.z();
  expect("radius");
  in >> word >> word >> word;  // "double 1 LOOKUP_TABLE" then "default"
  in >> word;
  f.radius.resize(n);
  for (double& r : f.radius) in >> r;
  expect("body");
  in >> word >> word >> word >> word;
  f.body.resize(n);
  for (long& b : f.body) in >> b;
  expect("velocity");
  in >> word;
  f.speed_m_per_s.resize(n);
  for (double& s : f.speed_m_per_s) {
    double x, y, z;
    in >> x >> y >> z;
    s = std::sqrt(x * x + y * y + z * z);
  }
  if (!in) throw std::runtime_error(file.string() + ": truncated");
  return f;
}

// Body centroids (mean of the body's sphere centres).
std::map<long, Eigen::Vector3d> bodies(const Frame& f) {
  std::map<long, Eigen::Vector3d> sum;
  std::map<long, int> count;
  for (std::size_t i = 0; i < f.centre.size(); ++i) {
    auto [it, fresh] = sum.try_emplace(f.body[i], Eigen::Vector3d::Zero());
    it->second += f.centre[i];
    ++count[f.body[i]];
  }
  for (auto& [b, c] : sum) c /= count[b];
  return sum;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto a = parse_args(argc, argv);
    draftlab::bench::require_known(
        a, {"bin_mm", "fill_mm", "frames", "tube_mm"});
    if (!a.count("frames")) throw std::invalid_argument("frames=DIR is required");
    const std::filesystem::path dir = a.at("frames");
    const double tube_m = number(a, "tube_mm", 50) / 1000;
    const double fill_m = number(a, "fill_mm", 150) / 1000;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().filename().string().rfind("particles_", 0) == 0 && e.path().extension() == ".vtk")
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::invalid_argument("no particles_*.vtk in " + dir.string());

    std::printf("# frame: t s, top of any sphere mm, mean sphere centre height mm, particles with centroid inside the tube radius and above "
                "2 cm, particles' radius (plan) median / 95 %% mm, spheres' speed median / max m/s\n");
    Frame last;
    for (const auto& file : files) {
      Frame f = read_frame(file);
      double top = 0, mean_z = 0;
      for (std::size_t i = 0; i < f.centre.size(); ++i) {
        top = std::max(top, f.centre[i].z() + f.radius[i]);
        mean_z += f.centre[i].z() / static_cast<double>(f.centre.size());
      }
      long inside_high = 0;
      std::vector<double> plan_r;
      for (const auto& [b, c] : bodies(f)) {
        const double r = c.head<2>().norm();
        plan_r.push_back(r);
        if (r < tube_m && c.z() > 0.02) ++inside_high;
      }
      std::printf("t %.3f  top %6.1f  mean z %6.2f  in-tube>2cm %5ld of %5zu  r50 %5.1f r95 %5.1f  speed %.3f / %.3f\n", f.time_s,
                  top * 1000, mean_z * 1000, inside_high, plan_r.size(), quantile(plan_r, 0.5) * 1000, quantile(plan_r, 0.95) * 1000,
                  quantile(f.speed_m_per_s, 0.5), quantile(f.speed_m_per_s, 1.0));
      last = std::move(f);
    }

    // The last frame: the spheres the repose test measures (those below 1.2 fill heights).
    std::vector<Eigen::Vector3d> c;
    std::vector<double> r;
    for (std::size_t i = 0; i < last.centre.size(); ++i)
      if (last.centre[i].z() < 1.2 * fill_m) c.push_back(last.centre[i]), r.push_back(last.radius[i]);
    double mean_r = 0;
    for (double x : r) mean_r += x;
    mean_r /= static_cast<double>(r.size());
    const double bin_m = number(a, "bin_mm", 0) > 0 ? number(a, "bin_mm", 0) / 1000 : 2 * mean_r;
    const int azimuths = 8;
    double reach = 0;
    for (const auto& x : c) reach = std::max(reach, x.head<2>().norm());
    const int bins = static_cast<int>(reach / bin_m) + 1;
    std::vector<std::vector<double>> top(azimuths, std::vector<double>(static_cast<std::size_t>(bins), NAN));
    std::vector<long> spheres_in_bin(static_cast<std::size_t>(bins), 0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double rr = c[i].head<2>().norm();
      double phi = std::atan2(c[i].y(), c[i].x());
      if (phi < 0) phi += 2 * std::numbers::pi;
      const int s = std::min(azimuths - 1, static_cast<int>(phi / (2 * std::numbers::pi) * azimuths));
      const int b = std::min(bins - 1, static_cast<int>(rr / bin_m));
      double& t = top[static_cast<std::size_t>(s)][static_cast<std::size_t>(b)];
      const double z = c[i].z() + r[i];
      t = std::isnan(t) ? z : std::max(t, z);
      ++spheres_in_bin[static_cast<std::size_t>(b)];
    }
    std::printf("\n# last frame t %.3f s: %zu spheres measured, mean sphere radius %.2f mm, radial bin %.2f mm\n",
                last.time_s, c.size(), mean_r * 1000, bin_m * 1000);
    std::printf("# r_mm  spheres  surface top per azimuth 1..8 (mm above the plate; '-' none)\n");
    for (int b = 0; b < bins; ++b) {
      std::printf("%6.1f %7ld ", (b + 0.5) * bin_m * 1000, spheres_in_bin[static_cast<std::size_t>(b)]);
      for (int s = 0; s < azimuths; ++s) {
        const double t = top[static_cast<std::size_t>(s)][static_cast<std::size_t>(b)];
        if (std::isnan(t))
          std::printf("     -");
        else
          std::printf(" %5.1f", t * 1000);
      }
      std::printf("\n");
    }
    std::printf("\n# particles (centroids) per ring of 10 mm\n");
    std::map<int, long> ring;
    long beyond_tube = 0;
    const auto bs = bodies(last);
    for (const auto& [b, x] : bs) {
      ++ring[static_cast<int>(x.head<2>().norm() / 0.01)];
      if (x.head<2>().norm() > tube_m) ++beyond_tube;
    }
    for (const auto& [k, n] : ring) std::printf("%3d-%3d mm: %5ld\n", 10 * k, 10 * k + 10, n);
    std::printf("particles beyond the tube's radius: %ld of %zu\n", beyond_tube, bs.size());

    for (const Flank flank : {Flank::from_toe, Flank::height_band}) {
      HeapAngleOptions o;
      o.flank = flank;
      o.apex_xy = Eigen::Vector2d(0, 0);
      o.radial_bin_m = bin_m;
      const char* name = flank == Flank::from_toe ? "from_toe" : "height_band";
      HeapAngle h;
      try {
        h = measure_heap_angle(c, r, o);
      } catch (const std::invalid_argument& e) {
        std::printf("%s: %s\n", name, e.what());
        continue;
      }
      std::printf("%s: %.2f deg (spread %.2f, %d of %d azimuths), height %.1f mm:", name, h.mean_deg, h.spread_deg, h.fitted_azimuths, o.azimuths, h.height_m * 1000);
      for (double x : h.per_azimuth_deg) std::printf(" %.1f", x);
      std::printf("\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "repose_profile: %s\n", e.what());
    return 2;
  }
}
