// Every simulator fault (issue 3 item 6) through the replay path (serial::RecordedStream: the
// parser and the one stream-health policy, into a store): the readings stored are exactly the
// lines the simulator says it sent (its truth), less the first line of the stream, which the
// parser always discards. A frozen value is flagged, its repeats stay stored.
#include <gtest/gtest.h>
#include <unistd.h>

#include "draftlab/firmware/generate.hpp"
#include "draftlab/firmware/sink.hpp"
#include "draftlab/msi/format.hpp"
#include "draftlab/serial/stream_health.hpp"
#include "draftlab/store/store.hpp"

using namespace draftlab;
using firmware::TruthLine;

namespace {

firmware::Profile profile(firmware::Faults faults, const std::string& format = "string1",
                          msi::Unit unit = msi::Unit::kN) {
  firmware::Profile p;
  p.format = format;
  p.unit = unit;
  p.rate_hz = 10;
  p.seed = 11;
  p.faults = faults;
  firmware::RunProfile run;
  run.block = 1;
  run.speed_kph = 3;
  run.rake_deg = 45;
  run.depth_cm = 25;
  run.duration_s = 20;
  run.truth = {4.0, 0.2, 0.5, 2.0, 1.0, 1.0, 1.07};
  p.runs.push_back(run);
  return p;
}

struct Survivors {
  std::vector<double> kN;
  std::vector<store::EventRow> rejected;
  std::vector<store::EventRow> events;  // the stream-health events
};

// The watchdog's frozen threshold is 3 s by default; the profiles freeze for 3 s, so the
// tests judge at 2 s.
Survivors parse(const firmware::RunStream& s, const std::string& format, msi::Unit unit = msi::Unit::kN) {
  auto store = store::Store::open(":memory:");
  store::RunInfo info;
  const auto run = store.begin_run(store.begin_session("test", "", 0), info);
  serial::WatchdogConfig health;
  health.frozen_after = serial::Millis{2000};
  serial::RecordedStream stream(store, run, msi::make_format(format, {unit}), health);
  for (const auto& c : s.chunks) stream.bytes(c.at_s, c.bytes);
  stream.finish(s.chunks.empty() ? 0.0 : s.chunks.back().at_s);
  Survivors out;
  for (const auto& r : store.readings(run)) out.kN.push_back(r.kN);
  for (auto& e : store.events(run)) (e.kind == "rejected" ? out.rejected : out.events).push_back(e);
  return out;
}

// The lines the simulator sent as readings (good ones and a frozen value's repeats), less the
// stream's first line.
std::vector<double> expected(const firmware::RunStream& s) {
  std::vector<double> kN;
  for (const auto& l : s.lines)
    if ((l.kind == TruthLine::Kind::valid || l.kind == TruthLine::Kind::frozen) && l.line > 1) kN.push_back(l.kN);
  return kN;
}

std::size_t count(const firmware::RunStream& s, TruthLine::Kind kind) {
  std::size_t n = 0;
  for (const auto& l : s.lines) n += l.kind == kind;
  return n;
}

}  // namespace

TEST(SimulatorFaults, CleanStreamLosesOnlyTheFirstLine) {
  auto s = firmware::render_run(profile({}), 0);
  auto got = parse(s, "string1");
  ASSERT_EQ(s.lines.size(), 200u);  // 20 s at 10 Hz
  EXPECT_EQ(got.kN, expected(s));
  EXPECT_EQ(got.kN.size(), 199u);
  ASSERT_EQ(got.rejected.size(), 1u);
  EXPECT_EQ(got.rejected[0].reason, "first_line");
  EXPECT_TRUE(got.events.empty());
}

TEST(SimulatorFaults, SilenceIsADropoutAndNoGoodLineIsLost) {
  firmware::Faults f;
  f.silence = {{8.0, 3.0}};
  auto s = firmware::render_run(profile(f), 0);
  EXPECT_EQ(s.lines.size(), 170u);  // 30 lines (3 s at 10 Hz) never sent
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.events[0].kind, "dropout");
  EXPECT_EQ(got.events[1].kind, "dropout_end");
  EXPECT_NEAR(got.events[1].duration_s, 3.1, 1e-6);  // last line at 7.9 s, next at 11.0 s
}

// The value at 7.9 s repeated by 30 lines (8.0-10.9 s): flagged once, ended once, every
// reading kept; the end event counts the 31 identical readings over 3.0 s.
TEST(SimulatorFaults, FrozenValueRepeatsAreFlaggedAndKept) {
  firmware::Faults f;
  f.frozen = {{8.0, 3.0}};
  auto s = firmware::render_run(profile(f), 0);
  EXPECT_EQ(count(s, TruthLine::Kind::frozen), 30u);
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.events[0].kind, "frozen");
  EXPECT_EQ(got.events[1].kind, "frozen_end");
  EXPECT_EQ(got.events[1].count, 31);
  EXPECT_NEAR(got.events[1].duration_s, 3.1, 1e-6);  // the value changes at 11.0 s
}

TEST(SimulatorFaults, GarbageLinesAreRejectedNeverRead) {
  firmware::Faults f;
  f.garbage_rate_hz = 2.0;
  auto s = firmware::render_run(profile(f), 0);
  const auto garbage = count(s, TruthLine::Kind::garbage);
  EXPECT_GT(garbage, 10u);
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  EXPECT_EQ(got.rejected.size(), garbage + 1);  // and the first line
}

TEST(SimulatorFaults, StrayFFAtStartGoesWithTheFirstLine) {
  firmware::Faults f;
  f.stray_ff = true;
  auto s = firmware::render_run(profile(f), 0);
  EXPECT_EQ(s.chunks[0].bytes, "\xFF");
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  ASSERT_EQ(got.rejected.size(), 1u);
  EXPECT_EQ(got.rejected[0].raw[0], '\xFF');
}

TEST(SimulatorFaults, SplitWritesChangeNothingButTheChunks) {
  firmware::Faults f;
  f.split_writes = true;
  auto split = firmware::render_run(profile(f), 0);
  auto whole = firmware::render_run(profile({}), 0);
  EXPECT_GT(split.chunks.size(), whole.chunks.size());
  std::string a, b;
  for (auto& c : split.chunks) a += c.bytes;
  for (auto& c : whole.chunks) b += c.bytes;
  EXPECT_EQ(a, b);  // the same bytes, cut elsewhere
  EXPECT_EQ(parse(split, "string1").kN, expected(whole));
}

TEST(SimulatorFaults, EveryFaultAtOnceInEveryFormat) {
  firmware::Faults f;
  f.silence = {{4.0, 2.5}};
  f.frozen = {{12.0, 3.0}};
  f.garbage_rate_hz = 1.0;
  f.stray_ff = true;
  f.split_writes = true;
  for (const auto& [format, unit] : std::vector<std::pair<std::string, msi::Unit>>{
           {"string1", msi::Unit::kN}, {"bare", msi::Unit::kN}, {"sma", msi::Unit::lb}, {"condec", msi::Unit::kg}}) {
    auto p = profile(f, format, unit);
    p.decimals = unit == msi::Unit::kN ? 2 : 0;
    auto s = firmware::render_run(p, 0);
    auto got = parse(s, format, unit);
    EXPECT_EQ(got.kN, expected(s)) << format;
    // Framed formats (SMA, Condec) see the 0xFF before the first frame as stray bytes, and
    // then discard the first frame; newline formats discard the first line, 0xFF and all.
    const bool framed = format == "sma" || format == "condec";
    EXPECT_EQ(got.rejected.size(), count(s, TruthLine::Kind::garbage) + 1 + (framed ? 1 : 0)) << format;
  }
}

TEST(Simulator, SameProfileSameBytes) {
  firmware::Faults f;
  f.garbage_rate_hz = 1.0;
  f.split_writes = true;
  auto a = firmware::render_run(profile(f), 0);
  auto b = firmware::render_run(profile(f), 0);
  ASSERT_EQ(a.chunks.size(), b.chunks.size());
  for (std::size_t i = 0; i < a.chunks.size(); ++i) {
    EXPECT_EQ(a.chunks[i].bytes, b.chunks[i].bytes);
    EXPECT_EQ(a.chunks[i].at_s, b.chunks[i].at_s);
  }
}

TEST(Simulator, NoiseFreeTruthPrintsTheSteadyValue) {
  auto p = profile({});
  p.runs[0].truth = {2.34, 0.0};
  auto s = firmware::render_run(p, 0);
  for (const auto& l : s.lines) EXPECT_EQ(l.bytes, "   2.34 kN GROSS\r\n");
}

TEST(Simulator, FdSinkWritesToAnyDescriptor) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  firmware::FdSink sink(fds[1]);
  auto p = profile({});
  p.runs[0].duration_s = 0.3;
  auto s = firmware::render_run(p, 0);
  firmware::stream(s.chunks, sink, firmware::Pacing::as_fast_as_possible);
  close(fds[1]);
  std::string got;
  char buf[256];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  EXPECT_EQ(got.size(), 3u * 18u);  // three string-1 lines of 18 bytes
}
