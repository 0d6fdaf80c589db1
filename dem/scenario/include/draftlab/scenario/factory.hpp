#pragma once
// The particle factory (thesis Tables 5.7 and 5.8, EDEM's "dynamic factory"): a plate or box
// region, a count or a rate, a size distribution scaling the particle's radius, random position
// and orientation, an initial velocity, and a number of attempts to place each particle without
// overlapping what is already there; a particle that finds no free place is not created (and
// counted). The factory only decides where bodies go; the scenario adds them to the DEM system.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace draftlab::scenario {

enum class SizeKind { fixed, uniform, log_normal };

// Scale of the radius (1 = the template's size).
struct SizeDistribution {
  SizeKind kind = SizeKind::fixed;
  double scale = 1.0;      // fixed
  double min_scale = 0.5;  // uniform range; for log_normal, draws outside are drawn again
  double max_scale = 1.5;
  double mean = 1.0;       // log_normal: mean and standard deviation of the scale itself
  double sd = 0.0;
};

// Parses "fixed:S", "uniform:MIN:MAX" or "lognormal:MEAN:SD[:MIN:MAX]"; InputError names `field`.
SizeDistribution parse_size_distribution(const std::string& text, const std::string& field = "size");
std::string to_string(const SizeDistribution& d);

// Draws a scale. Log-normal: ln(scale) ~ N(mu, sigma) with sigma^2 = ln(1 + sd^2/mean^2) and
// mu = ln(mean) - sigma^2/2, so the scale has the stated mean and standard deviation.
double draw_scale(const SizeDistribution& d, std::mt19937_64& rng);

// Axis-aligned region; a plate has lo.z == hi.z. With `cylinder`, points are drawn in the
// vertical cylinder inscribed in the box (its axis at the box's centre, radius the smaller half
// side), e.g. to fill the tube of an angle-of-repose test.
struct Region {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  bool cylinder = false;
};

struct FactorySpec {
  Region region;
  std::optional<long> count;          // total to create; unlimited when empty (then a rate is needed)
  std::optional<double> rate_per_s;   // when empty, all of count at the first call
  double start_time_s = 0;
  SizeDistribution size;
  double bounding_radius_m = 0.004;   // of the unscaled body (a clump: its enclosing sphere)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  bool random_orientation = true;
  int attempts = 20;                  // thesis Table 5.7
  std::uint64_t seed = 1;
};

struct Placement {
  Eigen::Vector3d centre;
  Eigen::Quaterniond orientation;
  double scale = 1;
  Eigen::Vector3d velocity;
};

// What a factory has done, to carry it across a restart: its random stream and its counts. With
// the same spec, a factory restored from it places exactly what the original would have next.
struct FactoryState {
  std::string rng;  // std::mt19937_64's text form
  long created = 0;
  long failed = 0;
};

class ParticleFactory {
 public:
  // Throws InputError naming the field for an empty or inverted region, no count and no rate,
  // a negative rate or count, attempts < 1 or a bad size distribution.
  explicit ParticleFactory(FactorySpec spec);

  // The particles due by time t_s, each placed where its scaled bounding sphere overlaps no
  // obstacle (spheres already in the system near the region) and no earlier placement.
  std::vector<Placement> place_due(double t_s, std::span<const Eigen::Vector3d> obstacle_centres = {},
                                   std::span<const double> obstacle_radii = {});

  long created() const { return created_; }
  long failed() const { return failed_; }  // particles given up after all attempts
  bool finished() const { return spec_.count && created_ + failed_ >= *spec_.count; }
  const FactorySpec& spec() const { return spec_; }
  FactoryState state() const;
  // std::invalid_argument for a random stream that does not parse or negative counts.
  void restore(const FactoryState& state);

 private:
  struct Ball {
    Eigen::Vector3d c;
    double r;
  };
  long due(double t_s) const;
  bool free_at(const Eigen::Vector3d& c, double r) const;
  void insert(const Ball& b);
  long cell_key(long i, long j, long k) const { return (k * 8192 + j) * 8192 + i; }
  Eigen::Vector3d random_point();
  Eigen::Quaterniond random_orientation();

  FactorySpec spec_;
  std::mt19937_64 rng_;
  long created_ = 0;
  long failed_ = 0;
  double cell_m_ = 0;
  double largest_r_ = 0;
  std::unordered_map<long, std::vector<Ball>> grid_;
};

// A uniformly distributed rotation (Shoemake 1992, "Uniform random rotations", Graphics Gems III).
Eigen::Quaterniond uniform_rotation(std::mt19937_64& rng);

}  // namespace draftlab::scenario
