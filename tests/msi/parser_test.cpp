// Framing faults of the MSI stream (issue 3 item 1). Lines are MSI standard print string 1
// as laid out in the MSI-8000/7300 manuals, Table 6-1 (research/msi-protocol.md 1.4); every
// expected value is the number printed in the line itself.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "draftlab/msi/parser.hpp"

using namespace draftlab::msi;

namespace {

struct Collected {
  std::vector<Reading> readings;
  std::vector<Rejected> rejected;
};

Collected run(Parser& p, const std::string& bytes, bool finish = true) {
  Collected c;
  auto sink = [&](Outcome&& o) {
    if (auto* r = std::get_if<Reading>(&o))
      c.readings.push_back(std::move(*r));
    else
      c.rejected.push_back(std::get<Rejected>(std::move(o)));
  };
  p.feed(bytes, sink);
  if (finish)
    if (auto o = p.finish()) sink(std::move(*o));
  return c;
}

std::vector<double> values(const Collected& c) {
  std::vector<double> v;
  for (auto& r : c.readings) v.push_back(r.kN);
  return v;
}

const std::string kFirst = "   0.50 kN GROSS\r\n";  // discarded: first line of every stream

}  // namespace

TEST(MsiParser, FirstLineAfterStreamStartIsDiscarded) {
  Parser p;
  auto c = run(p, kFirst + "   1.25 kN GROSS\r\n");
  ASSERT_EQ(c.rejected.size(), 1u);
  EXPECT_EQ(c.rejected[0].reason, RejectReason::first_line);
  EXPECT_EQ(values(c), std::vector<double>({1.25}));
  EXPECT_EQ(p.counts().rejected[static_cast<int>(RejectReason::first_line)], 1u);
}

TEST(MsiParser, ReadsEveryLineWhateverTheByteBoundaries) {
  const std::string stream = kFirst + "   1.25 kN GROSS\r\n  -0.75 kN NET  \r\n  12.00 kN GROSS\r\n";
  for (std::size_t split = 1; split < stream.size(); ++split) {
    Parser p;
    Collected c;
    auto sink = [&](Outcome&& o) {
      if (auto* r = std::get_if<Reading>(&o)) c.readings.push_back(*r);
    };
    p.feed(stream.substr(0, split), sink);
    p.feed(stream.substr(split), sink);
    ASSERT_EQ(values(c), std::vector<double>({1.25, -0.75, 12.0})) << "split at " << split;
    EXPECT_EQ(c.readings[1].mode, Mode::net);
    EXPECT_EQ(c.readings[0].mode, Mode::gross);
  }
}

TEST(MsiParser, OneByteAtATimeGivesOneOutcomePerLine) {
  Parser p;
  const std::string stream = kFirst + "   1.25 kN GROSS\r\n";
  int outcomes = 0;
  std::uint64_t end = 0;
  for (char ch : stream)
    if (auto o = p.push(static_cast<std::uint8_t>(ch))) {
      ++outcomes;
      if (auto* r = std::get_if<Reading>(&*o)) end = r->end_offset;
    }
  EXPECT_EQ(outcomes, 2);
  EXPECT_EQ(end, stream.size());  // the reading ends at the last byte of the stream
}

TEST(MsiParser, RejectsStray0xFFAtPowerUpWithTheFirstLine) {
  Parser p;
  auto c = run(p, "\xFF" + kFirst + "   1.25 kN GROSS\r\n   1.30 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.25, 1.30}));
  ASSERT_EQ(c.rejected.size(), 1u);
  EXPECT_EQ(c.rejected[0].reason, RejectReason::first_line);
  EXPECT_EQ(c.rejected[0].raw[0], '\xFF');
}

TEST(MsiParser, RejectsLineWithStrayByteMidStream) {
  Parser p;
  auto c = run(p, kFirst + "   1.25 kN GROSS\r\n  \xFF" "1.30 kN GROSS\r\n   1.35 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.25, 1.35}));
  ASSERT_EQ(c.rejected.size(), 2u);
  EXPECT_EQ(c.rejected[1].reason, RejectReason::stray_byte);
}

TEST(MsiParser, RejectsLineWithTwoSigns) {
  Parser p;
  auto c = run(p, kFirst + "  --1.3 kN GROSS\r\n  -1-30 kN GROSS\r\n   1.35 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.35}));
  ASSERT_EQ(c.rejected.size(), 3u);
  EXPECT_EQ(c.rejected[1].reason, RejectReason::two_signs);
  EXPECT_EQ(c.rejected[2].reason, RejectReason::two_signs);
}

TEST(MsiParser, RejectsUnknownUnit) {
  Parser p;
  auto c = run(p, kFirst + "   1.25 oz GROSS\r\n   1.30 KN GROSS\r\n   1.35 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.35}));
  ASSERT_EQ(c.rejected.size(), 3u);
  EXPECT_EQ(c.rejected[1].reason, RejectReason::unknown_unit);
  EXPECT_EQ(c.rejected[2].reason, RejectReason::unknown_unit);  // units are case-sensitive
}

TEST(MsiParser, RejectsPartialLines) {
  Parser p;
  // A line cut short (the radio dropped bytes), then a stream that ends mid-line.
  auto c = run(p, kFirst + "  1.25 kN GROSS\r\n   1.30 kN GROSS\r\n   1.3");
  EXPECT_EQ(values(c), std::vector<double>({1.30}));
  ASSERT_EQ(c.rejected.size(), 3u);
  EXPECT_EQ(c.rejected[1].reason, RejectReason::partial);
  EXPECT_EQ(c.rejected[2].reason, RejectReason::partial);
  EXPECT_EQ(c.rejected[2].raw, "   1.3");
}

TEST(MsiParser, RejectsTooLongLinesOnceAndResynchronises) {
  Parser p;
  const std::string garbage(200, 'x');
  auto c = run(p, kFirst + "   1.25 kN GROSS\r\n" + garbage + "\r\n   1.30 kN GROSS   \r\n   1.35 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.25, 1.35}));
  ASSERT_EQ(c.rejected.size(), 3u);
  EXPECT_EQ(c.rejected[1].reason, RejectReason::too_long);
  EXPECT_EQ(c.rejected[2].reason, RejectReason::too_long);
}

TEST(MsiParser, RestartDiscardsPendingBytesAndTheNextLine) {
  Parser p;
  auto c = run(p, kFirst + "   1.25 kN GROSS\r\n   1.3", false);
  auto o = p.restart();
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(std::get<Rejected>(*o).reason, RejectReason::partial);
  auto d = run(p, "0 kN GROSS\r\n   1.40 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.25}));
  EXPECT_EQ(values(d), std::vector<double>({1.40}));
  ASSERT_EQ(d.rejected.size(), 1u);
  EXPECT_EQ(d.rejected[0].reason, RejectReason::first_line);
}

TEST(MsiParser, CountsEveryLineOnce) {
  Parser p;
  run(p, kFirst + "   1.25 kN GROSS\r\n  --1.3 kN GROSS\r\n   1.35 oz GROSS\r\n   1.40 kN GROSS\r\n");
  EXPECT_EQ(p.counts().lines, 5u);
  EXPECT_EQ(p.counts().readings, 2u);
  EXPECT_EQ(p.counts().rejected_total(), 3u);
}

TEST(MsiParser, GarbageNeverBecomesAReading) {
  // Dashes (a display showing no value), a line of noise, a mode that is no force.
  Parser p;
  auto c = run(p, kFirst + "------- kN GROSS\r\n#$%^&*()!@#$%^&*\r\n   1.25 kN TARE \r\n   1.25 kN GROSS\r\n");
  EXPECT_EQ(values(c), std::vector<double>({1.25}));
  EXPECT_EQ(c.rejected.size(), 4u);
}
