#include "draftlab/scenario/factory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "draftlab/core/error.hpp"

using namespace draftlab::scenario;

namespace {

bool any_overlap(const std::vector<Placement>& p, double r0) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if ((p[i].centre - p[j].centre).norm() < (p[i].scale + p[j].scale) * r0 - 1e-12) return true;
  return false;
}

}  // namespace

TEST(Factory, RateGivesTheNumberDueAtEachTime) {
  // Thesis Table 5.7: 4000 particles/s from t = 0. By 0.01 s, 40 are due; by 0.025 s, 100.
  FactorySpec s;
  s.region = {{0, 0, 0.5}, {0.4, 0.2, 0.5}};  // the 400 x 200 mm plate
  s.rate_per_s = 4000;
  s.bounding_radius_m = 0.004;
  ParticleFactory f(s);
  EXPECT_EQ(f.place_due(0.01).size(), 40u);
  EXPECT_EQ(f.place_due(0.025).size(), 60u);
  EXPECT_EQ(f.created(), 100);
  EXPECT_FALSE(f.finished());  // unlimited in number
}

TEST(Factory, CountCapsARateAndFinishes) {
  FactorySpec s;
  s.region = {{0, 0, 0}, {0.4, 0.2, 0.1}};
  s.rate_per_s = 1000;
  s.count = 50;
  ParticleFactory f(s);
  EXPECT_EQ(f.place_due(1.0).size(), 50u);
  EXPECT_TRUE(f.finished());
  EXPECT_TRUE(f.place_due(2.0).empty());
}

TEST(Factory, PlacementsNeverOverlapEachOtherOrObstacles) {
  FactorySpec s;
  s.region = {{0, 0, 0}, {0.05, 0.05, 0.05}};
  s.count = 2000;  // far more than fit: most must fail after their attempts
  s.size = {.kind = SizeKind::uniform, .min_scale = 0.8, .max_scale = 1.2};
  s.bounding_radius_m = 0.004;
  s.attempts = 20;
  const std::vector<Eigen::Vector3d> obstacles = {{0.025, 0.025, 0.025}};
  const std::vector<double> radii = {0.01};
  ParticleFactory f(s);
  const auto p = f.place_due(0.0, obstacles, radii);
  EXPECT_EQ(f.created() + f.failed(), 2000);
  EXPECT_GT(f.failed(), 0);
  EXPECT_EQ(static_cast<long>(p.size()), f.created());
  EXPECT_FALSE(any_overlap(p, s.bounding_radius_m));
  for (const auto& q : p) {
    EXPECT_GE((q.centre - obstacles[0]).norm(), 0.01 + q.scale * 0.004);
    EXPECT_TRUE((q.centre.array() >= s.region.lo.array()).all() && (q.centre.array() <= s.region.hi.array()).all());
  }
}

TEST(Factory, LogNormalScaleHasTheStatedMeanAndSd) {
  // Moment-matched log-normal: E = mean, SD = sd (analytic). 200k draws: standard error of the
  // mean 0.2/sqrt(2e5) = 4.5e-4.
  std::mt19937_64 rng(9);
  const SizeDistribution d{.kind = SizeKind::log_normal, .min_scale = 1e-6, .max_scale = 1e6, .mean = 1.0, .sd = 0.2};
  double s1 = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = draw_scale(d, rng);
    s1 += x;
    s2 += x * x;
  }
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.003);
  EXPECT_NEAR(sd, 0.2, 0.003);
}

TEST(Factory, BoundsTruncateTheLogNormal) {
  std::mt19937_64 rng(1);
  // Table 5.8 as printed: mean 0.7769, sd 1.82261 of the scale; bounded to [0.5, 1.5].
  const SizeDistribution d = parse_size_distribution("lognormal:0.7769:1.82261:0.5:1.5");
  for (int i = 0; i < 10000; ++i) {
    const double x = draw_scale(d, rng);
    ASSERT_GE(x, 0.5);
    ASSERT_LE(x, 1.5);
  }
}

TEST(Factory, RandomOrientationsAreUniform) {
  // For uniform rotations the rotated z axis is uniform on the sphere: E[z] = 0, E[z^2] = 1/3.
  std::mt19937_64 rng(4);
  double m1 = 0, m2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Quaterniond q = uniform_rotation(rng);
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
    const double z = (q * Eigen::Vector3d::UnitZ()).z();
    m1 += z;
    m2 += z * z;
  }
  EXPECT_NEAR(m1 / n, 0.0, 0.01);
  EXPECT_NEAR(m2 / n, 1.0 / 3.0, 0.01);
}

TEST(Factory, VelocityAndFixedOrientationAreApplied) {
  FactorySpec s;
  s.region = {{0, 0, 1}, {1, 1, 1}};
  s.count = 5;
  s.velocity = {0, 0, -20};  // thesis Table 5.8
  s.random_orientation = false;
  ParticleFactory f(s);
  for (const auto& p : f.place_due(0)) {
    EXPECT_EQ(p.velocity, Eigen::Vector3d(0, 0, -20));
    EXPECT_TRUE(p.orientation.isApprox(Eigen::Quaterniond::Identity()));
    EXPECT_DOUBLE_EQ(p.centre.z(), 1.0);  // a plate
  }
}

TEST(Factory, BadSpecificationsNameTheField) {
  FactorySpec s;
  s.region = {{0, 0, 0}, {1, 1, 1}};
  auto field_of = [](const FactorySpec& spec) {
    try {
      ParticleFactory f(spec);
    } catch (const draftlab::InputError& e) {
      return e.where().field;
    }
    return std::string("none");
  };
  EXPECT_EQ(field_of(s), "count");  // neither count nor rate
  s.count = 10;
  s.attempts = 0;
  EXPECT_EQ(field_of(s), "attempts");
  s.attempts = 20;
  s.region.hi.x() = -1;
  EXPECT_EQ(field_of(s), "region");
  EXPECT_THROW(parse_size_distribution("gaussian:1:2"), draftlab::InputError);
  EXPECT_THROW(parse_size_distribution("uniform:2:1"), draftlab::InputError);
  EXPECT_EQ(to_string(parse_size_distribution("uniform:0.9:1.1")), "uniform:0.9:1.1");
}

TEST(Factory, CylinderRegionStaysInTheInscribedCylinder) {
  FactorySpec s;
  s.region = {{-0.05, -0.05, 0}, {0.05, 0.05, 0.1}, true};
  s.count = 300;
  s.bounding_radius_m = 0.001;
  ParticleFactory f(s);
  double far = 0;
  for (const auto& p : f.place_due(0)) far = std::max(far, std::hypot(p.centre.x(), p.centre.y()));
  EXPECT_LE(far, 0.05);
  EXPECT_GT(far, 0.045);  // and fills it out to its wall (300 uniform draws)
}

// A factory restored from another's state (same spec) places what the other places next: the
// random stream and the counts are all a restart needs (the bed's saves rest on it).
TEST(Factory, RestoredStatePlacesWhatTheOriginalPlacesNext) {
  FactorySpec s;
  s.region = {{0, 0, 0.5}, {0.4, 0.2, 0.5}};
  s.rate_per_s = 4000;
  s.count = 150;
  s.size = {.kind = SizeKind::log_normal, .min_scale = 0.5, .max_scale = 1.5, .mean = 0.7769, .sd = 1.82261};
  s.seed = 42;
  ParticleFactory original(s);
  original.place_due(0.02);
  ParticleFactory restored(s);
  restored.restore(original.state());
  EXPECT_EQ(restored.created(), original.created());
  const auto a = original.place_due(0.05), b = restored.place_due(0.05);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre, b[i].centre);
    EXPECT_EQ(a[i].scale, b[i].scale);
    EXPECT_EQ(a[i].orientation.coeffs(), b[i].orientation.coeffs());
  }
  EXPECT_EQ(restored.finished(), original.finished());
  // A fresh factory of the same seed would place differently from here: the state matters.
  ParticleFactory fresh(s);
  EXPECT_NE(fresh.place_due(0.03).front().centre, a.front().centre);
  EXPECT_THROW(restored.restore({"not a random stream", 0, 0}), std::invalid_argument);
  EXPECT_THROW(restored.restore({original.state().rng, -1, 0}), std::invalid_argument);
}
