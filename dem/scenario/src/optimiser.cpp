#include "draftlab/scenario/optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace draftlab::scenario {
namespace {

std::vector<double> clamp01(std::vector<double> x) {
  for (double& v : x) v = std::clamp(v, 0.0, 1.0);
  return x;
}

std::vector<double> affine(const std::vector<double>& a, const std::vector<double>& b, double t) {
  // a + t (b - a)
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
  return out;
}

}  // namespace

NelderMeadResult nelder_mead(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                             const NelderMeadOptions& o) {
  const std::size_t n = x0.size();
  if (n == 0) throw std::invalid_argument("Nelder-Mead needs at least one variable");
  const double dn = static_cast<double>(n);
  // Gao & Han (2012), Comput. Optim. Appl. 51: coefficients that keep the method effective for n > 2.
  // In one and two dimensions they are the classical 1, 2, 1/2, 1/2.
  const bool classic = n <= 2;
  const double alpha = 1.0, beta = classic ? 2.0 : 1.0 + 2.0 / dn, gamma = classic ? 0.5 : 0.75 - 1.0 / (2.0 * dn),
               delta = classic ? 0.5 : 1.0 - 1.0 / dn;
  NelderMeadResult r;
  struct Vertex {
    std::vector<double> x;
    double f;
  };
  bool stop = false;
  auto eval = [&](std::vector<double> x) -> Vertex {
    x = clamp01(std::move(x));
    const double v = f(x);
    ++r.evaluations;
    r.history.push_back({x, v});
    if (v <= o.target_value || (o.accept && o.accept(x, v))) stop = true;
    return {std::move(x), v};
  };
  std::vector<Vertex> s;
  s.push_back(eval(clamp01(x0)));
  for (std::size_t i = 0; i < n && !stop && r.evaluations < o.max_evaluations; ++i) {
    std::vector<double> x = s[0].x;
    // Step away from the nearer wall so the simplex does not collapse onto a face of the box.
    x[i] += (x[i] + o.initial_step <= 1.0) ? o.initial_step : -o.initial_step;
    s.push_back(eval(x));
  }
  auto by_f = [](const Vertex& a, const Vertex& b) { return a.f < b.f; };
  while (!stop && s.size() == n + 1 && r.evaluations < o.max_evaluations) {
    std::sort(s.begin(), s.end(), by_f);
    const double spread = s.back().f - s.front().f;
    double size = 0;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t k = 0; k < n; ++k) size = std::max(size, std::abs(s[i].x[k] - s[0].x[k]));
    if (spread < o.f_tolerance || size < o.x_tolerance) break;
    std::vector<double> c(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) c[k] += s[i].x[k] / dn;
    const Vertex refl = eval(affine(c, s[n].x, -alpha));
    if (stop) {
      s[n] = refl;
      break;
    }
    // The budget may end with the reflection: keep it if it helps, and evaluate nothing more.
    if (r.evaluations >= o.max_evaluations) {
      if (refl.f < s[n].f) s[n] = refl;
      break;
    }
    if (refl.f < s[0].f) {
      const Vertex exp = eval(affine(c, s[n].x, -alpha * beta));
      s[n] = exp.f < refl.f ? exp : refl;
    } else if (refl.f < s[n - 1].f) {
      s[n] = refl;
    } else {
      const bool outside = refl.f < s[n].f;
      const Vertex con = eval(outside ? affine(c, refl.x, gamma) : affine(c, s[n].x, gamma));
      if (con.f < std::min(refl.f, s[n].f)) {
        s[n] = con;
      } else {
        for (std::size_t i = 1; i <= n && !stop && r.evaluations < o.max_evaluations; ++i)
          s[i] = eval(affine(s[0].x, s[i].x, delta));
      }
    }
  }
  const auto best = std::min_element(r.history.begin(), r.history.end(),
                                     [](const Evaluation& a, const Evaluation& b) { return a.f < b.f; });
  r.x = best->x;
  r.f = best->f;
  r.reached_target = stop;
  return r;
}

}  // namespace draftlab::scenario
