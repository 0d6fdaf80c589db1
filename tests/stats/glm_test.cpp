// The Type III GLM on small designs whose sums of squares are known in closed form, and its
// errors. (R agreement on realistic designs: r_reference_test.cpp and thesis_test.cpp.)
#include "draftlab/stats/glm.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "draftlab/core/error.hpp"

using namespace draftlab;
using namespace draftlab::stats;

namespace {

Dataset one_way(const std::vector<std::string>& g, const std::vector<double>& y) {
  Dataset d;
  d.add_variable("y", y).add_factor("g", g);
  return d;
}

// 2 x 2 design, unequal cells: A1B1 {1, 2}, A1B2 {3, 5}, A2B1 {6, 7, 8}, A2B2 {10}.
Dataset unbalanced_2x2() {
  Dataset d;
  d.add_variable("y", {1, 2, 3, 5, 6, 7, 8, 10})
      .add_factor("a", {"a1", "a1", "a1", "a1", "a2", "a2", "a2", "a2"})
      .add_factor("b", {"b1", "b1", "b2", "b2", "b1", "b1", "b1", "b2"});
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Glm, BalancedOneWayMatchesTextbookAnova) {
  // Groups {1,2,3}, {4,5,6}, {7,8,9}: between SS = 3((2-5)^2 + 0 + (8-5)^2) = 54 on 2 df,
  // within SS = 3 * 2 = 6 on 6 df, F = 27; for F(2, n) P(F > f) = (1 + 2f/n)^(-n/2) = 10^-3.
  const auto g = glm_type3(
      one_way({"a", "a", "a", "b", "b", "b", "c", "c", "c"}, {1, 2, 3, 4, 5, 6, 7, 8, 9}), "y", {{"g"}});
  ASSERT_EQ(g.terms.size(), 1u);
  EXPECT_EQ(g.terms[0].source, "g");
  EXPECT_NEAR(g.terms[0].ss, 54.0, 1e-12);
  EXPECT_EQ(g.terms[0].df, 2);
  EXPECT_NEAR(*g.terms[0].f, 27.0, 1e-12);
  EXPECT_NEAR(*g.terms[0].p, 1e-3, 1e-15);
  EXPECT_NEAR(g.error.ss, 6.0, 1e-12);
  EXPECT_EQ(g.error.df, 6);
  EXPECT_NEAR(g.intercept.ss, 9 * 25.0, 1e-11);  // balanced: n * mean^2
  EXPECT_NEAR(g.corrected_model.ss, 54.0, 1e-12);
  EXPECT_NEAR(g.model.ss, 54.0 + 225.0, 1e-11);
  EXPECT_NEAR(g.total.ss, 285.0, 1e-11);
  EXPECT_NEAR(g.corrected_total.ss, 60.0, 1e-12);
  EXPECT_NEAR(g.r2, 0.9, 1e-14);
  EXPECT_NEAR(g.r2_adj, 1.0 - 0.1 * 8.0 / 6.0, 1e-14);
  EXPECT_NEAR(g.r2_uncorrected, 279.0 / 285.0, 1e-14);
  EXPECT_NEAR(g.r2_adj_uncorrected, 1.0 - (6.0 / 285.0) * 9.0 / 6.0, 1e-14);
  EXPECT_FALSE(g.error.f.has_value());
  EXPECT_FALSE(g.total.ms.has_value());
}

TEST(Glm, UnbalancedOneWayInterceptIsTheUnweightedMeanOfCellMeans) {
  // Sum-to-zero coding: intercept = (2 + 5 + 10)/3 with variance sigma^2 sum(1/n_i)/k^2 =
  // sigma^2 (1/2 + 1/3 + 1/2)/9, so SS = (17/3)^2 / (4/27) = 216.75 (SPSS Type III intercept).
  const auto g =
      glm_type3(one_way({"a", "a", "b", "b", "b", "c", "c"}, {1, 3, 4, 5, 6, 9, 11}), "y", {{"g"}});
  EXPECT_NEAR(g.intercept.ss, 216.75, 1e-11);
  const double mean = 39.0 / 7.0;
  EXPECT_NEAR(g.terms[0].ss,
              2 * std::pow(2 - mean, 2) + 3 * std::pow(5 - mean, 2) + 2 * std::pow(10 - mean, 2), 1e-11);
  EXPECT_NEAR(g.error.ss, 6.0, 1e-12);
  EXPECT_EQ(g.error.df, 4);
}

TEST(Glm, UnbalancedTwoWayType3IsTheTestOfUnweightedMarginalMeans) {
  // Type III SS of a 2x2 effect = L^2 / sum(c^2/n) with L the contrast of cell means with
  // coefficients c = +-1/2: cell means 1.5, 4, 7, 10 with n 2, 2, 3, 1, sum(c^2/n) = 7/12.
  // A: L = (1.5 + 4 - 7 - 10)/2; B: L = (1.5 - 4 + 7 - 10)/2; A:B: L = (1.5 - 4 - 7 + 10)/2.
  const auto g = glm_type3(unbalanced_2x2(), "y", {{"a"}, {"b"}, {"a", "b"}});
  EXPECT_NEAR(g.terms[0].ss, 5.75 * 5.75 * 12.0 / 7.0, 1e-11);
  EXPECT_NEAR(g.terms[1].ss, 2.75 * 2.75 * 12.0 / 7.0, 1e-11);
  EXPECT_NEAR(g.terms[2].ss, 0.25 * 0.25 * 12.0 / 7.0, 1e-12);
  EXPECT_EQ(g.terms[2].source, "a:b");
  EXPECT_NEAR(g.error.ss, 0.5 + 2.0 + 2.0, 1e-12);  // within-cell SS
  EXPECT_EQ(g.error.df, 4);
  // Intercept = mean of cell means 5.625; its variance factor sum(1/n)/16 = (7/3)/16.
  EXPECT_NEAR(g.intercept.ss, 5.625 * 5.625 * 16.0 * 3.0 / 7.0, 1e-10);
}

TEST(Glm, FittedPlusResidualIsTheResponse) {
  const auto d = unbalanced_2x2();
  const auto g = glm_type3(d, "y", {{"a"}, {"b"}, {"a", "b"}});
  // Full factorial: fitted values are the cell means.
  const double cell_means[] = {1.5, 1.5, 4, 4, 7, 7, 7, 10};
  for (std::size_t r = 0; r < d.rows(); ++r) {
    EXPECT_NEAR(g.fitted[r], cell_means[r], 1e-13);
    EXPECT_NEAR(g.fitted[r] + g.residuals[r], d.variable("y")[r], 1e-14);
  }
}

TEST(Glm, SaturatedModelHasNoErrorDfAndNoF) {
  Dataset d;
  d.add_variable("y", {1, 2, 4, 8})
      .add_factor("a", {"1", "1", "2", "2"})
      .add_factor("b", {"1", "2", "1", "2"});
  const auto g = glm_type3(d, "y", {{"a"}, {"b"}, {"a", "b"}});
  EXPECT_EQ(g.error.df, 0);
  EXPECT_NEAR(g.error.ss, 0.0, 1e-24);
  for (const auto& t : g.terms) EXPECT_FALSE(t.f.has_value());
  EXPECT_TRUE(std::isnan(g.r2_adj));
}

TEST(Glm, EmptyCellMakesTheInteractionInestimable) {
  Dataset d;  // no row has a = a2 and b = b2
  d.add_variable("y", {1, 2, 3, 4, 5, 6})
      .add_factor("a", {"a1", "a1", "a1", "a1", "a2", "a2"})
      .add_factor("b", {"b1", "b2", "b1", "b2", "b1", "b1"});
  const auto msg = error_of([&] { glm_type3(d, "y", {{"a"}, {"b"}, {"a", "b"}}); });
  EXPECT_NE(msg.find("term 'a:b' is not estimable"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a=a2, b=b2"), std::string::npos) << msg;
  // Main effects alone are estimable from the same data.
  EXPECT_NO_THROW(glm_type3(d, "y", {{"a"}, {"b"}}));
}

TEST(Glm, FactorWithOneLevelNamesItsSourceColumn) {
  Dataset d;
  d.add_variable("y", {1, 2, 3}).add_factor("block", {"1", "1", "1"}, "block_no");
  d.source_file = "runs.csv";
  d.source_lines = {4, 5, 6};
  try {
    glm_type3(d, "y", {{"block"}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "runs.csv");
    EXPECT_EQ(e.where().field, "block_no");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(std::string(e.what()).find("single level"), std::string::npos);
  }
}

TEST(Glm, UnusedLevelsAreDroppedAsRDoes) {
  const auto d = one_way({"a", "a", "a", "b", "b", "b", "c", "c", "c"}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  const auto g = glm_type3(d.select_rows({0, 1, 2, 6, 7, 8}), "y", {{"g"}});  // level b has no rows
  EXPECT_EQ(g.terms[0].df, 1);
  EXPECT_NEAR(g.terms[0].ss, 6 * 9.0, 1e-12);  // means 2 and 8 about 5: 6 * 3^2
}

TEST(Glm, MissingResponseOrFactorAndConstantResponseAreErrors) {
  const auto d = one_way({"a", "a", "b", "b"}, {1, 2, 3, 4});
  EXPECT_THROW(glm_type3(d, "draft", {{"g"}}), InputError);
  EXPECT_THROW(glm_type3(d, "y", {{"soil"}}), InputError);
  EXPECT_THROW(glm_type3(one_way({"a", "a", "b", "b"}, {1, 1, 1, 1}), "y", {{"g"}}), InputError);
  EXPECT_THROW(glm_type3(one_way({"a", "b"}, {1, 2}), "y", {{"g"}, {"g"}}),
               InputError);  // more parameters than rows
}

TEST(Terms, DefaultIsMainEffectsThenAllTwoWayInteractions) {
  const auto t = main_effects_and_two_way({"block", "speed", "rake", "depth"});
  std::vector<std::string> names;
  for (const auto& x : t) names.push_back(term_name(x));
  EXPECT_EQ(names, (std::vector<std::string>{"block", "speed", "rake", "depth", "block:speed", "block:rake",
                                             "block:depth", "speed:rake", "speed:depth", "rake:depth"}));
}

TEST(Terms, ParsingExpandsStarsOrdersFactorsAndDropsDuplicates) {
  Dataset d;
  d.add_variable("y", {1, 2})
      .add_factor("block", {"1", "2"})
      .add_factor("speed", {"3", "5"})
      .add_factor("rake", {"30", "45"});
  auto names = [&](const std::string& spec) {
    std::vector<std::string> out;
    for (const auto& t : parse_terms(spec, d)) out.push_back(term_name(t));
    return out;
  };
  EXPECT_EQ(names("speed*rake"), (std::vector<std::string>{"speed", "rake", "speed:rake"}));
  EXPECT_EQ(names("rake:speed, block speed:rake"), (std::vector<std::string>{"speed:rake", "block"}));
  EXPECT_EQ(names("block*speed*rake").size(), 7u);
  EXPECT_EQ(names("block*speed*rake").back(), "block:speed:rake");
  for (const char* bad : {"", "soil", "block::speed", "block:"}) {
    try {
      parse_terms(bad, d);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().field, "--terms") << bad;
    }
  }
}

TEST(Glm, ConfoundedFactorsAreNamedAsSuch) {
  Dataset d;  // b's levels follow a's exactly: no empty cell of b, but b adds nothing
  d.add_variable("y", {1, 2, 3, 5})
      .add_factor("a", {"1", "1", "2", "2"})
      .add_factor("b", {"x", "x", "y", "y"});
  const auto msg = error_of([&] { glm_type3(d, "y", {{"a"}, {"b"}}); });
  EXPECT_NE(msg.find("term 'b' is not estimable: its columns are confounded"), std::string::npos) << msg;
}

TEST(Glm, CovariateAloneIsTheSimpleRegression) {
  // y on x (x = 1..5, y = 2,4,5,4,5): regression SS = 3.6, residual 2.4 on 3 df, F = 4.5;
  // the intercept's Type III SS is t^2 MSE = 2.2^2 / (1/5 + 9/10).
  Dataset d;
  d.add_variable("y", {2, 4, 5, 4, 5}).add_variable("x", {1, 2, 3, 4, 5});
  const auto g = glm_type3(d, "y", {{"x"}});
  EXPECT_EQ(g.terms[0].df, 1);
  EXPECT_NEAR(g.terms[0].ss, 3.6, 1e-13);
  EXPECT_NEAR(*g.terms[0].f, 4.5, 1e-12);
  EXPECT_NEAR(g.error.ss, 2.4, 1e-13);
  EXPECT_NEAR(g.intercept.ss, 2.2 * 2.2 / 1.1, 1e-12);
  EXPECT_THROW(glm_type3(d, "y", {{"y"}}), InputError);  // the response cannot explain itself
}

TEST(Terms, CovariatesFollowFactorsInInteractionNames) {
  Dataset d;
  d.add_variable("y", {1, 2}).add_variable("run_order", {1, 2}).add_factor("depth", {"15", "25"});
  const auto t = parse_terms("run_order*depth", d);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(term_name(t[2]), "depth:run_order");
}
