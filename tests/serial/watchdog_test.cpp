// The watchdog's rules, driven by synthetic times. Every expected number follows from the
// configuration in the test by the rule it checks (stated beside it); nothing is measured.
#include "draftlab/serial/watchdog.hpp"

#include <gtest/gtest.h>

using namespace draftlab::serial;
using namespace std::chrono_literals;

namespace {
const SteadyTime t0{};

std::vector<EventKind> kinds(const std::vector<WatchdogEvent>& events) {
  std::vector<EventKind> out;
  for (const auto& e : events) out.push_back(e.kind);
  return out;
}

WatchdogConfig config_100ms() {
  WatchdogConfig c;
  c.line_interval = 100ms;
  c.dropout_factor = 5.0;  // threshold 5 x 100 ms = 500 ms
  c.frozen_after = 1000ms;
  c.garbage_lines = 3;
  c.garbage_window = 1000ms;
  return c;
}
}  // namespace

TEST(Watchdog, SilenceLongerThanFactorTimesIntervalIsOneDropoutEndedByTheNextLine) {
  Watchdog w(config_100ms());
  w.start(t0);
  EXPECT_EQ(w.dropout_threshold(), 500ms);  // 5 x 100 ms
  EXPECT_TRUE(w.on_reading(t0 + 100ms, 1.0, "GROSS").empty());
  EXPECT_TRUE(w.on_tick(t0 + 600ms).empty());  // 500 ms of silence: not yet longer than 500 ms
  auto e = w.on_tick(t0 + 601ms);
  ASSERT_EQ(kinds(e), std::vector{EventKind::dropout});
  EXPECT_EQ(e[0].since, t0 + 100ms);
  EXPECT_TRUE(w.on_tick(t0 + 900ms).empty());  // one dropout, not one per tick
  e = w.on_reading(t0 + 2100ms, 1.1, "GROSS");
  ASSERT_EQ(kinds(e), std::vector{EventKind::dropout_end});
  EXPECT_EQ(e[0].at - e[0].since, 2000ms);  // the gap: 2100 - 100 ms
  EXPECT_EQ(w.dropouts(), 1);
}

TEST(Watchdog, SilenceFromTheStartBeforeAnyLineIsADropout) {
  Watchdog w(config_100ms());
  w.start(t0);
  EXPECT_EQ(kinds(w.on_tick(t0 + 501ms)), std::vector{EventKind::dropout});
}

TEST(Watchdog, LearnsTheLineIntervalFromSpanOverCountWhenNotConfigured) {
  WatchdogConfig c;
  c.dropout_factor = 4.0;
  c.fallback_interval = 1000ms;
  c.min_dropout = 50ms;
  Watchdog w(c);
  w.start(t0);
  EXPECT_EQ(w.line_interval(), 1000ms);  // nothing learned yet: the fallback
  // 11 lines over 200 ms, jittered and two pairs clumped into one read: 200 ms / 10 gaps.
  double value = 0.0;
  for (auto at : {0ms, 25ms, 35ms, 60ms, 80ms, 80ms, 120ms, 140ms, 160ms, 160ms, 200ms})
    w.on_reading(t0 + at, value += 1.0, "GROSS");
  EXPECT_EQ(w.line_interval(), 20ms);
  EXPECT_EQ(w.dropout_threshold(), 80ms);  // 4 x 20 ms
}

TEST(Watchdog, DropoutThresholdNeverBelowTheLatencyFloor) {
  WatchdogConfig c;
  c.line_interval = 5ms;
  c.dropout_factor = 5.0;
  c.min_dropout = 100ms;
  EXPECT_EQ(Watchdog(c).dropout_threshold(), 100ms);  // 25 ms scaled, floored at 100 ms
}

TEST(Watchdog, IdenticalReadingsBeyondFrozenAfterAreOneFrozenEventEndedWhenTheValueMoves) {
  Watchdog w(config_100ms());
  w.start(t0);
  std::vector<WatchdogEvent> all;
  for (int i = 0; i <= 15; ++i) {  // the same 2.5 kN every 100 ms for 1.5 s
    auto e = w.on_reading(t0 + i * 100ms, 2.5, "GROSS");
    all.insert(all.end(), e.begin(), e.end());
  }
  ASSERT_EQ(kinds(all), std::vector{EventKind::frozen});
  // First reading at 0 ms; the first one more than 1000 ms later is the one at 1100 ms,
  // the 12th identical reading.
  EXPECT_EQ(all[0].at, t0 + 1100ms);
  EXPECT_EQ(all[0].count, 12);
  auto e = w.on_reading(t0 + 1600ms, 2.6, "GROSS");
  ASSERT_EQ(kinds(e), std::vector{EventKind::frozen_end});
  EXPECT_EQ(e[0].count, 16);  // readings 0..15
  EXPECT_EQ(w.frozen_events(), 1);
}

TEST(Watchdog, ASteadyButNoisyValueIsNotFrozen) {
  Watchdog w(config_100ms());
  w.start(t0);
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(w.on_reading(t0 + i * 100ms, 2.5 + (i % 2) * 0.01, "GROSS").empty());
}

TEST(Watchdog, ModeChangeBreaksAStreakOfIdenticalValues) {
  Watchdog w(config_100ms());
  w.start(t0);
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(w.on_reading(t0 + i * 100ms, 2.5, i % 2 ? "NET" : "GROSS").empty());
}

TEST(Watchdog, KRejectedLinesWithinTheWindowAreOneGarbageBurst) {
  Watchdog w(config_100ms());
  w.start(t0);
  EXPECT_TRUE(w.on_rejected(t0 + 0ms).empty());
  EXPECT_TRUE(w.on_rejected(t0 + 1500ms).empty());  // first one fell out of the 1 s window
  EXPECT_TRUE(w.on_rejected(t0 + 1600ms).empty());
  auto e = w.on_rejected(t0 + 1700ms);  // 3 within 1500..1700 ms
  ASSERT_EQ(kinds(e), std::vector{EventKind::garbage_burst});
  EXPECT_EQ(e[0].since, t0 + 1500ms);
  EXPECT_EQ(e[0].count, 3);
  EXPECT_TRUE(w.on_rejected(t0 + 1800ms).empty());  // still the same burst
  w.on_reading(t0 + 2300ms, 1.0, "GROSS");  // good lines keep the silence check quiet
  w.on_reading(t0 + 2700ms, 1.1, "GROSS");
  EXPECT_TRUE(w.on_tick(t0 + 2700ms).empty());  // 900 ms since the last rejected line
  e = w.on_tick(t0 + 2801ms);
  ASSERT_EQ(kinds(e), std::vector{EventKind::garbage_end});
  EXPECT_EQ(e[0].count, 4);
  EXPECT_EQ(w.garbage_bursts(), 1);
}

TEST(Watchdog, GarbageLinesAreNotSilence) {
  Watchdog w(config_100ms());
  w.start(t0);
  for (int i = 1; i <= 20; ++i) {
    w.on_rejected(t0 + i * 100ms);
    EXPECT_TRUE(w.on_tick(t0 + i * 100ms + 50ms).empty());
  }
  EXPECT_EQ(w.dropouts(), 0);
}

TEST(Watchdog, NoDropoutWhileTheDeviceIsGoneAndTheGapIsTheReconnectEvent) {
  Watchdog w(config_100ms());
  w.start(t0);
  w.on_reading(t0 + 100ms, 1.0, "GROSS");
  EXPECT_EQ(kinds(w.on_vanished(t0 + 150ms, "eof")), std::vector{EventKind::device_vanished});
  EXPECT_TRUE(w.on_tick(t0 + 3000ms).empty());
  auto e = w.on_back(t0 + 3150ms, "reopened");
  ASSERT_EQ(kinds(e), std::vector{EventKind::device_back});
  EXPECT_EQ(e[0].at - e[0].since, 3000ms);  // 150 ms .. 3150 ms
  EXPECT_TRUE(w.on_tick(t0 + 3600ms).empty());  // silence counts from the reopen: 450 ms
  EXPECT_EQ(kinds(w.on_tick(t0 + 3651ms)), std::vector{EventKind::dropout});
}

TEST(Backoff, DoublesFromInitialUpToTheCapAndResets) {
  Backoff b(100ms, 1000ms);
  EXPECT_EQ(b.next(), 100ms);
  EXPECT_EQ(b.next(), 200ms);
  EXPECT_EQ(b.next(), 400ms);
  EXPECT_EQ(b.next(), 800ms);
  EXPECT_EQ(b.next(), 1000ms);  // 1600 capped
  EXPECT_EQ(b.next(), 1000ms);
  b.reset();
  EXPECT_EQ(b.next(), 100ms);
}

TEST(CommitPacer, StartsEarlyByTwiceTheSlowestRecentCommitSoDataIsDurableWithinTheInterval) {
  CommitPacer p(250ms);
  EXPECT_EQ(p.next_delay(), 125ms);  // nothing timed yet: half the interval
  p.took(10ms);
  p.took(30ms);
  p.took(5ms);
  EXPECT_EQ(p.next_delay(), 190ms);  // 250 - 2 x 30
  p.took(400ms);                     // a pathological fsync: never below a quarter interval
  EXPECT_EQ(p.next_delay(), 62500us);
}

TEST(CommitPacer, KeepsAtLeastTenMillisecondsForTimerLateness) {
  CommitPacer p(250ms);
  p.took(1ms);
  EXPECT_EQ(p.next_delay(), 240ms);  // 250 - max(2 x 1, 10)
}
