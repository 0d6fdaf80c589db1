#include "draftlab/stats/glm.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <map>
#include <sstream>

#include "draftlab/core/error.hpp"

namespace draftlab::stats {

namespace {

// A factor as the model sees it (only the levels that occur, renumbered 0..k-1), or a
// numeric covariate, which enters with its raw values as R's lm does.
struct UsedFactor {
  const Factor* factor = nullptr;
  const std::vector<double>* covariate = nullptr;
  std::string name;
  std::vector<std::size_t> used_levels;  // indices into factor->levels
  std::vector<std::size_t> codes;        // per row, 0..k-1
  std::size_t k() const { return used_levels.size(); }
  Eigen::Index columns() const { return covariate ? 1 : static_cast<Eigen::Index>(k() - 1); }
  double value(std::size_t row, std::size_t column) const;
};

InputLocation location_of(const Dataset& data, const std::string& field,
                          std::optional<std::size_t> row = {}) {
  InputLocation at{data.source_file, std::nullopt, field};
  if (row && *row < data.source_lines.size()) at.line = data.source_lines[*row];
  return at;
}

UsedFactor use_factor(const Dataset& data, const std::string& name, const std::string& response) {
  UsedFactor u;
  u.name = name;
  if (!data.has_factor(name)) {
    if (!data.has_variable(name) || name == response)
      throw InputError(location_of(data, name), "the model names '" + name +
                                                    "', which is neither a factor nor a numeric "
                                                    "column of the data other than the response");
    u.covariate = &data.variable(name);
    for (std::size_t r = 0; r < u.covariate->size(); ++r)
      if (!std::isfinite((*u.covariate)[r]))
        throw InputError(location_of(data, name, r), "value is not a finite number");
    return u;
  }
  u.factor = &data.factor(name);
  const Factor& f = *u.factor;
  std::vector<long> remap(f.levels.size(), -1);
  for (std::size_t level = 0; level < f.levels.size(); ++level)
    if (f.rows_at(level) > 0) {
      remap[level] = static_cast<long>(u.used_levels.size());
      u.used_levels.push_back(level);
    }
  if (u.k() < 2) {
    std::string msg = "factor '" + f.name + "' has a single level";
    if (u.k() == 1)
      msg += " ('" + f.levels[u.used_levels[0]] + "' in all " + std::to_string(f.codes.size()) + " rows)";
    msg += "; a model term needs at least two levels";
    throw InputError(location_of(data, f.source_column, std::size_t{0}), msg);
  }
  for (auto c : f.codes) u.codes.push_back(static_cast<std::size_t>(remap[c]));
  return u;
}

// Sum-to-zero coding (R's contr.sum): level j < k-1 is the unit vector e_j, the last level
// is all -1, so each effect's levels sum to zero and the intercept is the unweighted mean
// of the cell means: the parameterisation under which dropping a term tests Type III.
double contr_sum(std::size_t level, std::size_t column, std::size_t k) {
  if (level == k - 1) return -1.0;
  return level == column ? 1.0 : 0.0;
}

double UsedFactor::value(std::size_t row, std::size_t column) const {
  return covariate ? (*covariate)[row] : contr_sum(codes[row], column, k());
}

struct TermColumns {
  Eigen::Index start = 0;
  Eigen::Index count = 0;
};

// Columns of a term: every product of one column per factor (its contrasts) or covariate
// (its values), in R's order (the first factor varying fastest).
Eigen::MatrixXd term_matrix(const std::vector<const UsedFactor*>& fs, std::size_t n) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(n), 1);
  for (const UsedFactor* f : fs) {
    const Eigen::Index kc = f->columns();
    Eigen::MatrixXd next(m.rows(), m.cols() * kc);
    for (Eigen::Index c = 0; c < kc; ++c)
      for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index r = 0; r < m.rows(); ++r)
          next(r, c * m.cols() + j) =
              m(r, j) * f->value(static_cast<std::size_t>(r), static_cast<std::size_t>(c));
    m = std::move(next);
  }
  return m;
}

Eigen::Index rank_of(const Eigen::MatrixXd& x) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-10);
  return qr.rank();
}

// Residual sum of squares of v regressed on the columns of x (x of full column rank).
double residual_ss(const Eigen::MatrixXd& x, const Eigen::VectorXd& v) {
  if (x.cols() == 0) return v.squaredNorm();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::VectorXd qtv = qr.householderQ().adjoint() * v;
  return qtv.tail(v.size() - x.cols()).squaredNorm();
}

Eigen::MatrixXd drop_columns(const Eigen::MatrixXd& x, Eigen::Index start, Eigen::Index count) {
  Eigen::MatrixXd out(x.rows(), x.cols() - count);
  out.leftCols(start) = x.leftCols(start);
  out.rightCols(x.cols() - start - count) = x.rightCols(x.cols() - start - count);
  return out;
}

std::string describe_cell(const std::vector<const UsedFactor*>& fs, const std::vector<std::size_t>& levels) {
  std::string s;
  for (std::size_t i = 0; i < fs.size(); ++i) {
    if (i) s += ", ";
    s += fs[i]->factor->name + "=" + fs[i]->factor->levels[fs[i]->used_levels[levels[i]]];
  }
  return s;
}

// Why a term has fewer independent columns than it should: the empty cells of its factors'
// cross-classification, when there are any, else confounding with earlier terms.
[[noreturn]] void throw_inestimable(const Dataset& data, const Term& term,
                                    const std::vector<const UsedFactor*>& parts) {
  std::vector<const UsedFactor*> fs;  // the factors of the term; covariates define no cells
  for (const UsedFactor* p : parts)
    if (p->factor) fs.push_back(p);
  std::map<std::vector<std::size_t>, std::size_t> counts;
  for (std::size_t r = 0; r < data.rows(); ++r) {
    std::vector<std::size_t> cell;
    for (const UsedFactor* f : fs) cell.push_back(f->codes[r]);
    ++counts[cell];
  }
  std::vector<std::string> empty;
  std::vector<std::size_t> cell(fs.size(), 0);
  while (!fs.empty()) {
    if (!counts.count(cell)) empty.push_back(describe_cell(fs, cell));
    std::size_t i = 0;
    while (i < cell.size() && ++cell[i] == fs[i]->k()) cell[i++] = 0;
    if (i == cell.size()) break;
  }
  std::string msg = "term '" + term_name(term) + "' is not estimable: ";
  if (!empty.empty()) {
    msg += "the design has no rows with " + empty.front();
    if (empty.size() > 1) msg += " (and " + std::to_string(empty.size() - 1) + " more empty cells)";
    msg += "; leave the term out (--terms) or add the missing runs";
  } else {
    msg += "its columns are confounded with the terms before it";
  }
  throw InputError(location_of(data, term_name(term)), msg);
}

AnovaRow tested_row(std::string source, double ss, int df, double mse, int df_error) {
  AnovaRow row{std::move(source), ss, df, ss / df, std::nullopt, std::nullopt};
  if (df_error > 0 && mse > 0.0 && df > 0) {
    row.f = *row.ms / mse;
    const boost::math::fisher_f_distribution<double> dist(df, df_error);
    row.p = *row.f > 0.0 ? boost::math::cdf(boost::math::complement(dist, *row.f)) : 1.0;
  }
  return row;
}

}  // namespace

std::string term_name(const Term& term) {
  std::string s;
  for (std::size_t i = 0; i < term.size(); ++i) s += (i ? ":" : "") + term[i];
  return s;
}

std::vector<Term> main_effects_and_two_way(const std::vector<std::string>& factors) {
  std::vector<Term> out;
  for (const auto& f : factors) out.push_back({f});
  for (std::size_t i = 0; i < factors.size(); ++i)
    for (std::size_t j = i + 1; j < factors.size(); ++j) out.push_back({factors[i], factors[j]});
  return out;
}

std::vector<Term> parse_terms(const std::string& spec, const Dataset& data) {
  // Factors in dataset order, then numeric covariates in dataset order.
  auto order = [&](const std::string& name) {
    const auto& fs = data.factors();
    const auto& vs = data.variables();
    for (std::size_t i = 0; i < fs.size(); ++i)
      if (fs[i].name == name) return i;
    for (std::size_t i = 0; i < vs.size(); ++i)
      if (vs[i].name == name) return fs.size() + i;
    std::string factors, columns;
    for (const auto& f : fs) factors += (factors.empty() ? "" : ", ") + f.name;
    for (const auto& v : vs) columns += (columns.empty() ? "" : ", ") + v.name;
    throw InputError({"", std::nullopt, "--terms"}, "unknown factor '" + name + "' (factors: " + factors +
                                                        "; numeric columns usable as covariates: " + columns +
                                                        ")");
  };
  std::vector<Term> out;
  auto add = [&](Term t) {
    std::sort(t.begin(), t.end(),
              [&](const std::string& a, const std::string& b) { return order(a) < order(b); });
    t.erase(std::unique(t.begin(), t.end()), t.end());
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(std::move(t));
  };
  std::string normalised = spec;
  std::replace(normalised.begin(), normalised.end(), ',', ' ');
  std::istringstream in(normalised);
  std::string token;
  while (in >> token) {
    const char sep = token.find('*') != std::string::npos ? '*' : ':';
    Term factors;
    std::size_t start = 0;
    while (true) {
      const auto end = token.find(sep, start);
      const std::string name =
          token.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (name.empty() || name.find_first_of(":*") != std::string::npos)
        throw InputError({"", std::nullopt, "--terms"}, "cannot read term '" + token + "'");
      order(name);
      factors.push_back(name);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    if (sep == ':') {
      add(factors);
    } else {
      // a*b*c: every non-empty subset, lower orders first, as R expands it.
      const std::size_t m = factors.size();
      for (std::size_t size = 1; size <= m; ++size)
        for (unsigned mask = 1; mask < (1u << m); ++mask) {
          if (static_cast<std::size_t>(__builtin_popcount(mask)) != size) continue;
          Term t;
          for (std::size_t i = 0; i < m; ++i)
            if (mask & (1u << i)) t.push_back(factors[i]);
          add(t);
        }
    }
  }
  if (out.empty()) throw InputError({"", std::nullopt, "--terms"}, "no terms given");
  return out;
}

GlmResult glm_type3(const Dataset& data, const std::string& response, const std::vector<Term>& terms) {
  if (!data.has_variable(response))
    throw InputError(location_of(data, response), "the data have no numeric column '" + response + "'");
  const auto& yv = data.variable(response);
  const std::size_t n = data.rows();

  std::map<std::string, UsedFactor> used;
  for (const auto& t : terms) {
    if (t.empty()) throw InputError(location_of(data, ""), "a model term names no factor");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::find(t.begin() + static_cast<long>(i) + 1, t.end(), t[i]) != t.end())
        throw InputError(location_of(data, term_name(t)),
                         "term '" + term_name(t) + "' names '" + t[i] + "' twice");
    for (const auto& f : t)
      if (!used.count(f)) used.emplace(f, use_factor(data, f, response));
  }

  // Design matrix: intercept, then each term's columns.
  std::vector<Eigen::MatrixXd> blocks;
  std::vector<std::vector<const UsedFactor*>> term_factors;
  Eigen::Index p = 1;
  for (const auto& t : terms) {
    std::vector<const UsedFactor*> fs;
    for (const auto& f : t) fs.push_back(&used.at(f));
    blocks.push_back(term_matrix(fs, n));
    term_factors.push_back(fs);
    p += blocks.back().cols();
  }
  if (static_cast<Eigen::Index>(n) < p)
    throw InputError(location_of(data, response), "the model has " + std::to_string(p) +
                                                      " parameters but the data only " + std::to_string(n) +
                                                      " rows");
  Eigen::MatrixXd X(static_cast<Eigen::Index>(n), p);
  X.col(0).setOnes();
  std::vector<TermColumns> cols;
  Eigen::Index at = 1;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    X.middleCols(at, blocks[i].cols()) = blocks[i];
    cols.push_back({at, blocks[i].cols()});
    at += blocks[i].cols();
  }
  if (rank_of(X) < p) {
    // Find the first term that adds dependent columns, to name it.
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const Eigen::Index upto = cols[i].start + cols[i].count;
      if (rank_of(X.leftCols(upto)) < upto) throw_inestimable(data, terms[i], term_factors[i]);
    }
  }

  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  double y_sum = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    if (!std::isfinite(yv[r]))
      throw InputError(location_of(data, response, r), "value is not a finite number");
    y(static_cast<Eigen::Index>(r)) = yv[r];
    y_sum += yv[r];
  }
  const double y_mean = y_sum / static_cast<double>(n);

  // Fitted values and residuals from the QR's orthogonal factor: accurate even when the
  // residual SS is tiny next to the total (Table 5.12: .091 against 194).
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
  Eigen::VectorXd qty = qr.householderQ().adjoint() * y;
  Eigen::VectorXd fitted_part = qty;
  fitted_part.tail(static_cast<Eigen::Index>(n) - p).setZero();
  const Eigen::VectorXd fitted = qr.householderQ() * fitted_part;
  const double rss = qty.tail(static_cast<Eigen::Index>(n) - p).squaredNorm();
  const int df_error = static_cast<int>(static_cast<Eigen::Index>(n) - p);
  const double mse = df_error > 0 ? rss / df_error : 0.0;

  GlmResult g;
  g.response = response;
  g.n = n;
  // Type III SS of a term: dropping its columns raises the residual SS by the residual SS
  // of the full fit's fitted values on the reduced design (the reduced space lies inside
  // the full one), computed directly so it never comes out negative.
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const double ss = residual_ss(drop_columns(X, cols[i].start, cols[i].count), fitted);
    g.terms.push_back(tested_row(term_name(terms[i]), ss, static_cast<int>(cols[i].count), mse, df_error));
  }
  g.intercept = tested_row("Intercept", residual_ss(drop_columns(X, 0, 1), fitted), 1, mse, df_error);

  double ss_cm = 0.0, ss_model = 0.0, ss_total = 0.0, ss_ct = 0.0;
  for (Eigen::Index r = 0; r < static_cast<Eigen::Index>(n); ++r) {
    ss_cm += (fitted(r) - y_mean) * (fitted(r) - y_mean);
    ss_model += fitted(r) * fitted(r);
    ss_total += y(r) * y(r);
    ss_ct += (y(r) - y_mean) * (y(r) - y_mean);
  }
  if (!(ss_ct > 0.0))
    throw InputError(location_of(data, response), "the response is constant: nothing to analyse");
  const int df_cm = static_cast<int>(p - 1);
  if (df_cm > 0)
    g.corrected_model = tested_row("Corrected Model", ss_cm, df_cm, mse, df_error);
  else
    g.corrected_model = {"Corrected Model", ss_cm, 0, std::nullopt, std::nullopt, std::nullopt};
  g.model = tested_row("Model", ss_model, static_cast<int>(p), mse, df_error);
  g.error = {"Error",      rss,         df_error, df_error > 0 ? std::optional<double>(mse) : std::nullopt,
             std::nullopt, std::nullopt};
  g.total = {"Total", ss_total, static_cast<int>(n), std::nullopt, std::nullopt, std::nullopt};
  g.corrected_total = {"Corrected Total", ss_ct,        static_cast<int>(n) - 1,
                       std::nullopt,      std::nullopt, std::nullopt};
  const double nd = static_cast<double>(n);
  g.r2 = ss_cm / ss_ct;
  g.r2_uncorrected = ss_model / ss_total;
  if (df_error > 0) {
    g.r2_adj = 1.0 - (1.0 - g.r2) * (nd - 1.0) / df_error;
    g.r2_adj_uncorrected = 1.0 - (1.0 - g.r2_uncorrected) * nd / df_error;
  } else {
    g.r2_adj = g.r2_adj_uncorrected = std::nan("");
  }
  g.fitted.resize(n);
  g.residuals.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    g.fitted[r] = fitted(static_cast<Eigen::Index>(r));
    g.residuals[r] = yv[r] - g.fitted[r];
  }
  return g;
}

}  // namespace draftlab::stats
