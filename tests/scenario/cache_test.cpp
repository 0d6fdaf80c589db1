#include "draftlab/scenario/cache.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace draftlab::scenario;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  auto d = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace

TEST(PredictionCache, StoredResultIsFoundUnderTheSameKey) {
  PredictionCache c(fresh_dir("cache_same"));
  const std::string k = cache_key({{"rake_deg", key_number(30)}, {"fidelity", "fast"}, {"engine", "1"}});
  EXPECT_FALSE(c.find(k));
  c.store(k, {{"draft_kN", 1.25}, {"ci_low_kN", 1.1}});
  const auto v = c.find(k);
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(v->at("draft_kN"), 1.25);
  EXPECT_DOUBLE_EQ(v->at("ci_low_kN"), 1.1);
}

TEST(PredictionCache, AChangedParameterIsAnotherKey) {
  PredictionCache c(fresh_dir("cache_changed"));
  const std::string a = cache_key({{"static_friction", key_number(0.4)}, {"rake_deg", "30"}});
  const std::string b = cache_key({{"static_friction", key_number(0.41)}, {"rake_deg", "30"}});
  c.store(a, {{"draft_kN", 1.0}});
  EXPECT_TRUE(c.find(a));
  EXPECT_FALSE(c.find(b));
}

TEST(PredictionCache, KeyIsIndependentOfInsertionOrderAndNumberSpelling) {
  EXPECT_EQ(cache_key({{"a", key_number(0.1)}, {"b", "x"}}), cache_key({{"b", "x"}, {"a", key_number(0.10)}}));
}

TEST(PredictionCache, ValuesRoundTripExactly) {
  PredictionCache c(fresh_dir("cache_exact"));
  const double v = 0.1 + 0.2;  // not representable in a short decimal
  c.store("k=1\n", {{"x", v}});
  EXPECT_EQ(c.find("k=1\n")->at("x"), v);
}

TEST(PredictionCache, AForeignOrDamagedEntryIsNotServed) {
  PredictionCache c(fresh_dir("cache_damaged"));
  const std::string k = "k=2\n";
  c.store(k, {{"x", 1}});
  std::ofstream(c.entry_path(k), std::ios::trunc) << "k=3\n--\nx=1\n";  // another key under this name
  EXPECT_FALSE(c.find(k));
  std::ofstream(c.entry_path(k), std::ios::trunc) << "k=2\n--\nx=not-a-number\n";
  EXPECT_FALSE(c.find(k));
}
