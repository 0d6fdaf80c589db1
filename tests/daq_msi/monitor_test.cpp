// The stream monitor: dropouts and frozen values (research/msi-protocol.md 4.2, items 1-2).
#include <gtest/gtest.h>

#include "draftlab/msi/monitor.hpp"

using namespace draftlab::msi;

namespace {

struct Result {
  std::vector<double> kN;
  std::vector<MonitorEvent> events;
};

// Readings at 10 Hz (0.1 s apart) unless a time is given.
Result watch(const std::vector<std::pair<double, double>>& time_and_kN, MonitorOptions o = {}) {
  Result r;
  StreamMonitor m(o, [&](TimedReading&& t) { r.kN.push_back(t.reading.kN); },
                  [&](MonitorEvent&& e) { r.events.push_back(e); });
  for (auto [t, v] : time_and_kN) {
    Reading reading;
    reading.kN = v;
    m.push({reading, t});
  }
  m.finish();
  return r;
}

}  // namespace

TEST(StreamMonitor, ShortRepeatsPassThrough) {
  auto r = watch({{0.0, 1.0}, {0.1, 1.0}, {0.2, 1.0}, {0.3, 2.0}, {0.4, 2.0}});
  EXPECT_EQ(r.kN, std::vector<double>({1.0, 1.0, 1.0, 2.0, 2.0}));
  EXPECT_TRUE(r.events.empty());
}

TEST(StreamMonitor, FrozenValueKeepsTheFirstAndDropsTheRepeats) {
  // 1.5 kN first seen at 0.2 s, repeated until 2.7 s: 2.5 s >= the 2 s threshold.
  std::vector<std::pair<double, double>> in = {{0.0, 1.0}, {0.1, 1.1}};
  for (int i = 0; i <= 25; ++i) in.push_back({0.2 + 0.1 * i, 1.5});
  in.push_back({2.8, 1.2});
  auto r = watch(in);
  EXPECT_EQ(r.kN, std::vector<double>({1.0, 1.1, 1.5, 1.2}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, MonitorEvent::Kind::frozen);
  EXPECT_EQ(r.events[0].count, 25u);
  EXPECT_NEAR(r.events[0].at_s, 0.2, 1e-12);
}

TEST(StreamMonitor, FrozenAtTheEndOfTheStreamIsStillReported) {
  std::vector<std::pair<double, double>> in;
  for (int i = 0; i < 30; ++i) in.push_back({0.1 * i, 3.0});
  auto r = watch(in);
  EXPECT_EQ(r.kN, std::vector<double>({3.0}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].count, 29u);
}

TEST(StreamMonitor, ZeroThresholdDisablesFrozenDetection) {
  std::vector<std::pair<double, double>> in;
  for (int i = 0; i < 30; ++i) in.push_back({0.1 * i, 3.0});
  auto r = watch(in, {2.0, 0.0});
  EXPECT_EQ(r.kN.size(), 30u);
}

TEST(StreamMonitor, SilenceIsADropoutAndLosesNoReading) {
  auto r = watch({{0.0, 1.0}, {0.1, 1.1}, {3.6, 1.2}, {3.7, 1.3}});
  EXPECT_EQ(r.kN, std::vector<double>({1.0, 1.1, 1.2, 1.3}));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, MonitorEvent::Kind::dropout);
  EXPECT_NEAR(r.events[0].duration_s, 3.5, 1e-12);
}
