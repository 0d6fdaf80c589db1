// Every simulator fault (issue 3 item 6) through the parser and the stream monitor: the
// readings that survive are exactly the good lines the simulator says it sent (its truth),
// less the first line of the stream, which the parser always discards.
#include <gtest/gtest.h>
#include <unistd.h>

#include "draftlab/firmware/generate.hpp"
#include "draftlab/firmware/sink.hpp"
#include "draftlab/msi/monitor.hpp"
#include "draftlab/msi/parser.hpp"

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
  std::vector<msi::Rejected> rejected;
  std::vector<msi::MonitorEvent> events;
};

Survivors parse(const firmware::RunStream& s, const std::string& format, msi::Unit unit = msi::Unit::kN) {
  Survivors out;
  msi::Parser parser(format, {unit});
  msi::StreamMonitor monitor({}, [&](msi::TimedReading&& r) { out.kN.push_back(r.reading.kN); },
                             [&](msi::MonitorEvent&& e) { out.events.push_back(e); });
  for (const auto& c : s.chunks)
    parser.feed(c.bytes, [&](msi::Outcome&& o) {
      if (auto* r = std::get_if<msi::Reading>(&o))
        monitor.push({*r, c.at_s});
      else
        out.rejected.push_back(std::get<msi::Rejected>(o));
    });
  if (auto o = parser.finish()) out.rejected.push_back(std::get<msi::Rejected>(*o));
  monitor.finish();
  return out;
}

// The good lines the simulator sent, less the stream's first line.
std::vector<double> expected(const firmware::RunStream& s) {
  std::vector<double> kN;
  for (const auto& l : s.lines)
    if (l.kind == TruthLine::Kind::valid && l.line > 1) kN.push_back(l.kN);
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
  EXPECT_EQ(got.rejected[0].reason, msi::RejectReason::first_line);
}

TEST(SimulatorFaults, SilenceIsADropoutAndNoGoodLineIsLost) {
  firmware::Faults f;
  f.silence = {{8.0, 3.0}};
  auto s = firmware::render_run(profile(f), 0);
  EXPECT_EQ(s.lines.size(), 170u);  // 30 lines (3 s at 10 Hz) never sent
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  ASSERT_EQ(got.events.size(), 1u);
  EXPECT_EQ(got.events[0].kind, msi::MonitorEvent::Kind::dropout);
  EXPECT_NEAR(got.events[0].duration_s, 3.1, 1e-3);  // last line at 7.9 s, next at 11.0 s
}

TEST(SimulatorFaults, FrozenValueRepeatsAreDropped) {
  firmware::Faults f;
  f.frozen = {{8.0, 3.0}};
  auto s = firmware::render_run(profile(f), 0);
  EXPECT_EQ(count(s, TruthLine::Kind::frozen), 30u);
  auto got = parse(s, "string1");
  EXPECT_EQ(got.kN, expected(s));
  ASSERT_EQ(got.events.size(), 1u);
  EXPECT_EQ(got.events[0].kind, msi::MonitorEvent::Kind::frozen);
  EXPECT_EQ(got.events[0].count, 30u);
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
