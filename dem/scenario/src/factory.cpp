#include "draftlab/scenario/factory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "draftlab/core/error.hpp"

namespace draftlab::scenario {
namespace {

double parse_number(const std::string& s, const std::string& field, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError({.field = field}, "'" + text + "' is not a size distribution (bad number '" + s + "')");
}

void validate(const SizeDistribution& d, const std::string& field) {
  auto bad = [&](const std::string& why) { throw InputError({.field = field}, "size distribution: " + why); };
  switch (d.kind) {
    case SizeKind::fixed:
      if (!(d.scale > 0)) bad("the fixed scale must be positive");
      break;
    case SizeKind::uniform:
      if (!(d.min_scale > 0) || !(d.max_scale >= d.min_scale)) bad("uniform needs 0 < min <= max");
      break;
    case SizeKind::log_normal:
      if (!(d.mean > 0) || !(d.sd >= 0)) bad("log-normal needs mean > 0 and sd >= 0");
      if (!(d.min_scale > 0) || !(d.max_scale >= d.min_scale)) bad("log-normal bounds need 0 < min <= max");
      break;
  }
}

}  // namespace

SizeDistribution parse_size_distribution(const std::string& text, const std::string& field) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  SizeDistribution d;
  const std::string kind = parts.empty() ? "" : parts[0];
  auto num = [&](std::size_t i) { return parse_number(parts[i], field, text); };
  if (kind == "fixed" && parts.size() == 2) {
    d.kind = SizeKind::fixed;
    d.scale = num(1);
  } else if (kind == "uniform" && parts.size() == 3) {
    d.kind = SizeKind::uniform;
    d.min_scale = num(1);
    d.max_scale = num(2);
  } else if (kind == "lognormal" && (parts.size() == 3 || parts.size() == 5)) {
    d.kind = SizeKind::log_normal;
    d.mean = num(1);
    d.sd = num(2);
    if (parts.size() == 5) {
      d.min_scale = num(3);
      d.max_scale = num(4);
    }
  } else {
    throw InputError({.field = field}, "'" + text +
                                           "' is not a size distribution: use fixed:S, uniform:MIN:MAX or "
                                           "lognormal:MEAN:SD[:MIN:MAX]");
  }
  validate(d, field);
  return d;
}

std::string to_string(const SizeDistribution& d) {
  std::ostringstream o;
  o.precision(15);
  switch (d.kind) {
    case SizeKind::fixed:
      o << "fixed:" << d.scale;
      break;
    case SizeKind::uniform:
      o << "uniform:" << d.min_scale << ":" << d.max_scale;
      break;
    case SizeKind::log_normal:
      o << "lognormal:" << d.mean << ":" << d.sd << ":" << d.min_scale << ":" << d.max_scale;
      break;
  }
  return o.str();
}

double draw_scale(const SizeDistribution& d, std::mt19937_64& rng) {
  switch (d.kind) {
    case SizeKind::fixed:
      return d.scale;
    case SizeKind::uniform:
      return std::uniform_real_distribution<double>(d.min_scale, d.max_scale)(rng);
    case SizeKind::log_normal: {
      const double sigma2 = std::log1p(d.sd * d.sd / (d.mean * d.mean));
      std::lognormal_distribution<double> ln(std::log(d.mean) - sigma2 / 2, std::sqrt(sigma2));
      // Redraw outside the bounds (a truncated distribution); after many misses take the bound,
      // so a distribution lying wholly outside them cannot loop for ever.
      for (int i = 0; i < 1000; ++i) {
        const double s = ln(rng);
        if (s >= d.min_scale && s <= d.max_scale) return s;
      }
      return std::clamp(d.mean, d.min_scale, d.max_scale);
    }
  }
  return d.scale;
}

Eigen::Quaterniond uniform_rotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = 2 * std::numbers::pi * u(rng), u3 = 2 * std::numbers::pi * u(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
}

ParticleFactory::ParticleFactory(FactorySpec spec) : spec_(std::move(spec)), rng_(spec_.seed) {
  const Region& g = spec_.region;
  for (int k = 0; k < 3; ++k)
    if (!(g.hi[k] >= g.lo[k]) || !std::isfinite(g.lo[k]) || !std::isfinite(g.hi[k]))
      throw InputError({.field = "region"}, "factory region is inverted or not finite");
  if (!spec_.count && !spec_.rate_per_s)
    throw InputError({.field = "count"}, "a factory needs a count, a rate or both");
  if (spec_.count && *spec_.count < 0) throw InputError({.field = "count"}, "count must not be negative");
  if (spec_.rate_per_s && !(*spec_.rate_per_s > 0)) throw InputError({.field = "rate"}, "rate must be positive");
  if (spec_.attempts < 1) throw InputError({.field = "attempts"}, "placement attempts must be at least 1");
  if (!(spec_.bounding_radius_m > 0))
    throw InputError({.field = "bounding_radius_m"}, "bounding radius must be positive");
  validate(spec_.size, "size");
  const double max_scale = spec_.size.kind == SizeKind::fixed ? spec_.size.scale : spec_.size.max_scale;
  cell_m_ = 2 * spec_.bounding_radius_m * max_scale;
}

FactoryState ParticleFactory::state() const {
  std::ostringstream rng;
  rng << rng_;
  return {rng.str(), created_, failed_};
}

void ParticleFactory::restore(const FactoryState& state) {
  std::istringstream in(state.rng);
  std::mt19937_64 rng;
  in >> rng;
  if (in.fail()) throw std::invalid_argument("factory state: the random stream does not parse");
  if (state.created < 0 || state.failed < 0) throw std::invalid_argument("factory state: negative counts");
  rng_ = rng;
  created_ = state.created;
  failed_ = state.failed;
}

long ParticleFactory::due(double t_s) const {
  long n = 0;
  if (spec_.rate_per_s) {
    const double elapsed = t_s - spec_.start_time_s;
    n = elapsed < 0 ? 0 : static_cast<long>(std::floor(*spec_.rate_per_s * elapsed + 1e-9));
  } else {
    n = t_s >= spec_.start_time_s ? *spec_.count : 0;
  }
  if (spec_.count) n = std::min(n, *spec_.count);
  return std::max(0L, n - created_ - failed_);
}

Eigen::Vector3d ParticleFactory::random_point() {
  const Region& g = spec_.region;
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(g.lo[k], g.hi[k])(rng_);
  if (g.cylinder) {
    // Uniform in the disc: radius as the square root of a uniform draw.
    const Eigen::Vector3d c = (g.lo + g.hi) / 2;
    const double radius = std::min(g.hi.x() - g.lo.x(), g.hi.y() - g.lo.y()) / 2;
    const double r = radius * std::sqrt(std::uniform_real_distribution<double>(0, 1)(rng_));
    const double phi = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng_);
    p.x() = c.x() + r * std::cos(phi);
    p.y() = c.y() + r * std::sin(phi);
  }
  return p;
}

bool ParticleFactory::free_at(const Eigen::Vector3d& c, double r) const {
  // Cells hold balls by centre; a ball of radius up to largest_r_ may reach from `reach` cells away.
  const long reach = static_cast<long>(std::ceil((r + largest_r_) / cell_m_));
  const long ci = static_cast<long>(std::floor(c.x() / cell_m_)), cj = static_cast<long>(std::floor(c.y() / cell_m_)),
             ck = static_cast<long>(std::floor(c.z() / cell_m_));
  for (long k = ck - reach; k <= ck + reach; ++k)
    for (long j = cj - reach; j <= cj + reach; ++j)
      for (long i = ci - reach; i <= ci + reach; ++i) {
        const auto it = grid_.find(cell_key(i, j, k));
        if (it == grid_.end()) continue;
        for (const Ball& b : it->second)
          if ((b.c - c).squaredNorm() < (b.r + r) * (b.r + r)) return false;
      }
  return true;
}

void ParticleFactory::insert(const Ball& b) {
  largest_r_ = std::max(largest_r_, b.r);
  grid_[cell_key(static_cast<long>(std::floor(b.c.x() / cell_m_)), static_cast<long>(std::floor(b.c.y() / cell_m_)),
                 static_cast<long>(std::floor(b.c.z() / cell_m_)))]
      .push_back(b);
}

std::vector<Placement> ParticleFactory::place_due(double t_s, std::span<const Eigen::Vector3d> obstacle_centres,
                                                  std::span<const double> obstacle_radii) {
  if (obstacle_centres.size() != obstacle_radii.size())
    throw std::invalid_argument("obstacle centres and radii differ in length");
  const long n = due(t_s);
  std::vector<Placement> out;
  if (n == 0) return out;
  // Obstacles from the system are re-read each call (they move); earlier placements are among them.
  grid_.clear();
  largest_r_ = 0;
  Eigen::Vector3d lo = spec_.region.lo, hi = spec_.region.hi;
  const double margin = 2 * cell_m_;
  for (std::size_t i = 0; i < obstacle_centres.size(); ++i) {
    const Eigen::Vector3d& c = obstacle_centres[i];
    if ((c.array() < lo.array() - margin - obstacle_radii[i]).any() ||
        (c.array() > hi.array() + margin + obstacle_radii[i]).any())
      continue;
    insert({c, obstacle_radii[i]});
  }
  for (long p = 0; p < n; ++p) {
    const double scale = draw_scale(spec_.size, rng_);
    const double r = scale * spec_.bounding_radius_m;
    bool placed = false;
    for (int a = 0; a < spec_.attempts && !placed; ++a) {
      const Eigen::Vector3d c = random_point();
      if (!free_at(c, r)) continue;
      insert({c, r});
      out.push_back({c, spec_.random_orientation ? uniform_rotation(rng_) : Eigen::Quaterniond::Identity(), scale,
                     spec_.velocity});
      placed = true;
    }
    if (placed)
      ++created_;
    else
      ++failed_;
  }
  return out;
}

}  // namespace draftlab::scenario
