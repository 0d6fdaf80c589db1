#include "draftlab/loop/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "draftlab/core/median.hpp"

namespace draftlab::loop {

namespace {

constexpr double kHuber = 1.345;

struct Evaluator {
  const FitProblem& problem;
  mutable std::vector<double> buffer;

  // Residuals response - predicted; false when the model cannot be evaluated there.
  bool residuals(std::span<const double> theta, std::vector<double>& r) const {
    try {
      problem.predict(theta, problem.rows, buffer);
    } catch (const std::exception&) {
      return false;
    }
    r.resize(problem.rows.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      r[i] = (*problem.response)[problem.rows[i]] - buffer[i];
      if (!std::isfinite(r[i])) return false;
    }
    return true;
  }
};

double weighted_ss(const std::vector<double>& r, const std::vector<double>& w) {
  double s = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) s += w[i] * r[i] * r[i];
  return s;
}

std::vector<double> huber_weights(const std::vector<double>& r, double scale) {
  std::vector<double> w(r.size(), 1.0);
  const double c = kHuber * std::max(scale, 1e-12);
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::abs(r[i]) > c) w[i] = c / std::abs(r[i]);
  return w;
}

double step_for(const FitProblem& p, std::size_t j) { return 1e-6 * (p.upper[j] - p.lower[j]); }

// Forward differences, backward where the forward point leaves the box.
bool jacobian(const Evaluator& ev, const std::vector<double>& theta, const std::vector<double>& r0, Eigen::MatrixXd& J) {
  const FitProblem& p = ev.problem;
  J.resize(static_cast<long>(r0.size()), static_cast<long>(theta.size()));
  std::vector<double> t = theta, r;
  for (std::size_t j = 0; j < theta.size(); ++j) {
    double h = step_for(p, j);
    if (theta[j] + h > p.upper[j]) h = -h;
    t[j] = theta[j] + h;
    if (!ev.residuals(t, r)) return false;
    // r = y - f, so df/dtheta = -(r - r0) / h.
    for (std::size_t i = 0; i < r.size(); ++i) J(static_cast<long>(i), static_cast<long>(j)) = -(r[i] - r0[i]) / h;
    t[j] = theta[j];
  }
  return true;
}

struct LmState {
  std::vector<double> theta;
  std::vector<double> r;
  int iterations = 0;
};

// Huber loss at threshold c (c = 0: least squares, halved).
double loss(const std::vector<double>& r, double c) {
  double s = 0.0;
  for (double x : r) {
    const double a = std::abs(x);
    s += c <= 0.0 || a <= c ? 0.5 * x * x : c * (a - 0.5 * c);
  }
  return s;
}

LmState levenberg_marquardt(const Evaluator& ev, std::vector<double> theta, double c, int max_iterations = 60) {
  const FitProblem& p = ev.problem;
  LmState s;
  if (!ev.residuals(theta, s.r)) throw std::runtime_error("the model cannot be evaluated at the start of a fit");
  double cost = loss(s.r, c);
  double lambda = 1e-3;
  Eigen::MatrixXd J;
  std::vector<double> trial_theta(theta.size()), trial_r;
  for (int it = 0; it < max_iterations; ++it) {
    s.iterations = it + 1;
    if (!jacobian(ev, theta, s.r, J)) break;
    const long n = J.rows(), m = J.cols();
    Eigen::VectorXd wv(n), rv(n);
    for (long i = 0; i < n; ++i) {
      const double r = s.r[static_cast<std::size_t>(i)];
      wv(i) = c > 0.0 && std::abs(r) > c ? c / std::abs(r) : 1.0;
      rv(i) = r;
    }
    const Eigen::MatrixXd A = J.transpose() * wv.asDiagonal() * J;
    const Eigen::VectorXd g = J.transpose() * (wv.asDiagonal() * rv);
    const double diag_floor = std::max(A.diagonal().maxCoeff() * 1e-12, 1e-300);
    bool accepted = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd M = A;
      for (long j = 0; j < m; ++j) M(j, j) += lambda * std::max(A(j, j), diag_floor);
      const Eigen::VectorXd delta = M.ldlt().solve(g);
      for (long j = 0; j < m; ++j) {
        const auto u = static_cast<std::size_t>(j);
        trial_theta[u] = std::clamp(theta[u] + delta(j), p.lower[u], p.upper[u]);
      }
      double trial_cost = std::numeric_limits<double>::infinity();
      if (ev.residuals(trial_theta, trial_r)) trial_cost = loss(trial_r, c);
      if (trial_cost < cost) {
        const double gain = (cost - trial_cost) / std::max(cost, 1e-300);
        double moved = 0.0;
        for (std::size_t j = 0; j < theta.size(); ++j)
          moved = std::max(moved, std::abs(trial_theta[j] - theta[j]) / (p.upper[j] - p.lower[j]));
        theta = trial_theta;
        s.r = trial_r;
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        accepted = true;
        if (gain < 1e-7 || moved < 1e-7) it = max_iterations;  // converged (far below the noise)
        break;
      }
      lambda *= 4.0;
    }
    if (!accepted) break;
  }
  s.theta = theta;
  return s;
}

}  // namespace

double robust_scale(std::span<const double> residuals) {
  if (residuals.empty()) return 0.0;
  std::vector<double> v(residuals.begin(), residuals.end());
  const double m = median(v);
  for (double& x : v) x = std::abs(x - m);
  return 1.4826 * median(v);
}

FitResult fit(const FitProblem& problem) {
  if (problem.starts.empty()) throw std::invalid_argument("fit needs a start");
  const Evaluator ev{problem, {}};
  const std::size_t n = problem.rows.size();
  // Several starts: a short unweighted descent from each, then the full fit from the best.
  std::vector<double> theta = problem.starts.front();
  auto clamp_all = [&](std::vector<double>& t) {
    for (std::size_t j = 0; j < t.size(); ++j) t[j] = std::clamp(t[j], problem.lower[j], problem.upper[j]);
  };
  clamp_all(theta);
  if (problem.starts.size() > 1) {
    double best_cost = std::numeric_limits<double>::infinity();
    const std::vector<double> unit(n, 1.0);
    for (auto start : problem.starts) {
      clamp_all(start);
      LmState s;
      try {
        s = levenberg_marquardt(ev, start, 0.0, 4);
      } catch (const std::runtime_error&) {
        continue;
      }
      const double cost = loss(s.r, 0.0);
      if (cost < best_cost) {
        best_cost = cost;
        theta = s.theta;
      }
    }
  }
  // Passes of the Huber fit, sigma re-estimated from each pass's residuals until it settles.
  LmState s;
  double scale = problem.initial_scale;
  if (scale <= 0.0) {
    std::vector<double> r0;
    if (!ev.residuals(theta, r0)) throw std::runtime_error("the model cannot be evaluated at the start of a fit");
    scale = robust_scale(r0);
  }
  const int passes = problem.robust ? 4 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    s = levenberg_marquardt(ev, theta, problem.robust ? kHuber * std::max(scale, 1e-12) : 0.0);
    theta = s.theta;
    const double next = robust_scale(s.r);
    const bool settled = std::abs(next - scale) <= 0.1 * std::max(scale, 1e-300);
    scale = next;
    if (settled) break;
  }
  struct Candidate {
    LmState state;
    std::vector<double> w;
    double scale;
  };
  const Candidate e{s, problem.robust ? huber_weights(s.r, scale) : std::vector<double>(n, 1.0), scale};



  FitResult out;
  out.theta = e.state.theta;
  out.residuals = e.state.r;
  out.weights = e.w;
  out.scale = e.scale;
  out.iterations = e.state.iterations;
  const std::size_t m = out.theta.size();
  out.standard_error.assign(m, std::numeric_limits<double>::quiet_NaN());
  out.at_bound.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double tol = 1e-6 * (problem.upper[j] - problem.lower[j]);
    out.at_bound[j] = out.theta[j] - problem.lower[j] < tol || problem.upper[j] - out.theta[j] < tol;
  }
  Eigen::MatrixXd J;
  if (m > 0 && n > m && jacobian(ev, out.theta, out.residuals, J)) {
    out.jacobian.assign(J.data(), J.data() + J.size());
    out.standard_error = standard_errors_holding(out, std::vector<bool>(m, false));
  }
  return out;
}

std::vector<double> standard_errors_holding(const FitResult& result, const std::vector<bool>& held) {
  const std::size_t m = result.theta.size(), n = result.residuals.size();
  std::vector<double> se(m, std::numeric_limits<double>::quiet_NaN());
  if (m == 0 || n <= m || result.jacobian.size() != n * m || held.size() != m) return se;
  std::vector<long> free;
  for (std::size_t j = 0; j < m; ++j)
    if (!held[j]) free.push_back(static_cast<long>(j));
  if (free.empty()) return se;
  const Eigen::Map<const Eigen::MatrixXd> J(result.jacobian.data(), static_cast<long>(n), static_cast<long>(m));
  Eigen::MatrixXd Jf(static_cast<long>(n), static_cast<long>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) Jf.col(static_cast<long>(k)) = J.col(free[k]);
  const Eigen::Map<const Eigen::VectorXd> w(result.weights.data(), static_cast<long>(n));
  const Eigen::MatrixXd A = Jf.transpose() * w.asDiagonal() * Jf;
  // The residual variance as the full fit's: holding a parameter changes its test, not the noise.
  const double s2 = weighted_ss(result.residuals, result.weights) / static_cast<double>(n - m);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
  if (cod.rank() != static_cast<long>(free.size())) return se;
  const Eigen::MatrixXd cov = s2 * cod.pseudoInverse();
  for (std::size_t k = 0; k < free.size(); ++k)
    se[static_cast<std::size_t>(free[k])] = std::sqrt(std::max(0.0, cov(static_cast<long>(k), static_cast<long>(k))));
  return se;
}

}  // namespace draftlab::loop
