#pragma once
// General linear model for factorial designs with Type III sums of squares, as SPSS
// UNIANOVA reports them (thesis Tables 5.4, 5.12). Factors are coded with sum-to-zero
// contrasts (R's contr.sum); the Type III SS of a term is the increase in residual SS when
// that term's columns are dropped from the full model, which equals R's
// drop1(lm(...), scope = . ~ ., test = "F") and car::Anova(type = 3) with contr.sum.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/stats/dataset.hpp"

namespace draftlab::stats {

// A model term: the factors it crosses. One factor is a main effect, more an interaction.
// A name that is a numeric variable of the dataset instead of a factor is a covariate: it
// enters with its raw values (one column), and crossed with a factor gives one slope per
// contrast, as in R's lm. (Type III with a covariate equals drop1 / car::Anova type 3 when the
// model holds the covariate's and the factor's main effects too.)
using Term = std::vector<std::string>;

// "block", "block:speed"
std::string term_name(const Term& term);

// Main effects of the given factors followed by all their two-way interactions, each
// interaction's factors in the given order: (block+speed+rake+depth)^2 as R writes it.
std::vector<Term> main_effects_and_two_way(const std::vector<std::string>& factors);

// Terms from a list such as "block,speed,rake,depth,block:speed" (commas or spaces between
// terms; "a*b" expands to a, b, a:b). Names are checked against data's factors and numeric
// variables; an interaction's names are put in dataset order (factors first) and duplicate
// terms are dropped; the terms keep the order given.
// Throws InputError with field "--terms" for an unknown factor or an empty list.
std::vector<Term> parse_terms(const std::string& spec, const Dataset& data);

struct AnovaRow {
  std::string source;  // term name, or "Intercept", "Corrected Model", "Error", ...
  double ss = 0.0;
  int df = 0;
  std::optional<double> ms;  // absent for the totals
  std::optional<double> f;   // absent for error and totals, and when the error has 0 df
  std::optional<double> p;
};

struct GlmResult {
  std::string response;
  std::size_t n = 0;
  std::vector<AnovaRow> terms;  // in the order asked for
  AnovaRow intercept;
  AnovaRow corrected_model;  // sum((fitted - mean)^2), df = model rank - 1
  AnovaRow model;            // uncorrected: corrected model + intercept = sum(fitted^2) (Table 5.4's "Model")
  AnovaRow error;
  AnovaRow total;                   // uncorrected: sum(y^2), df n
  AnovaRow corrected_total;         // sum((y - mean)^2), df n-1
  double r2 = 0.0;                  // corrected model / corrected total
  double r2_adj = 0.0;              // 1 - (1-r2)(n-1)/df_error
  double r2_uncorrected = 0.0;      // model / total, the form Table 5.4 printed (.997)
  double r2_adj_uncorrected = 0.0;  // 1 - (1-r2u) n / df_error
  std::vector<double> fitted;       // per row, for residual analyses
  std::vector<double> residuals;    // y - fitted
};

// Fits response ~ terms (with intercept). Throws InputError when:
//  - the response or a term's factor or covariate is missing from data (field: the name), or
//    a term names the response;
//  - a factor in a term has fewer than two levels with rows (field: its source column);
//  - a term is not estimable, e.g. an interaction with an empty cell (the message names the
//    term and the empty cell);
//  - there are fewer rows than model parameters.
GlmResult glm_type3(const Dataset& data, const std::string& response, const std::vector<Term>& terms);

}  // namespace draftlab::stats
