// ISO 8601 UTC <-> epoch seconds, the one grammar every file's time is read with.
// 2026-03-01T00:00:00Z is 1772323200 s after the epoch (20513 days x 86400 s; `date -u -d 2026-03-01 +%s`).
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "draftlab/core/time.hpp"

using draftlab::format_utc;
using draftlab::parse_utc;
using draftlab::utc_refusal;

TEST(UtcTime, FormatsAndParsesMilliseconds) {
  EXPECT_EQ(format_utc(1772323200.125), "2026-03-01T00:00:00.125Z");
  EXPECT_DOUBLE_EQ(*parse_utc("2026-03-01T00:00:00.125Z"), 1772323200.125);
  EXPECT_DOUBLE_EQ(*parse_utc("2026-03-01 00:00:00Z"), 1772323200.0);
}

TEST(UtcTime, FormatsRoundsToTheMillisecondAcrossMidnight) {
  // 23:59:59.9996 rounds up into the next day; the epoch itself; a leap day (2024-02-29 is
  // 19782 days after the epoch: `date -u -d 2024-02-29 +%s` = 1709164800).
  EXPECT_EQ(format_utc(1772323199.9996), "2026-03-01T00:00:00.000Z");
  EXPECT_EQ(format_utc(0.0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(format_utc(1709164800.5), "2024-02-29T00:00:00.500Z");
}

TEST(UtcTime, ReadsBackWhatItWrites) {
  for (double t : {0.0, 1709164800.5, 1772323200.125, 1772323259.999, 4102444800.0})
    EXPECT_DOUBLE_EQ(*parse_utc(format_utc(t)), t) << format_utc(t);
}

TEST(UtcTime, ReadsFractionsUpToNanoseconds) {
  EXPECT_DOUBLE_EQ(*parse_utc("2026-03-01T00:00:00.5Z"), 1772323200.5);
  // The fraction is the decimal's nearest double, as strtod reads "0.123456789".
  EXPECT_DOUBLE_EQ(*parse_utc("1970-01-01T00:00:00.123456789Z"), 0.123456789);
  EXPECT_FALSE(parse_utc("1970-01-01T00:00:00.1234567891Z"));  // ten digits
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00.Z"));            // a point without digits
}

TEST(UtcTime, RejectsWhatIsNotUtc) {
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00"));        // no zone: ambiguous
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00+02:00"));  // only Z is accepted
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00z"));
  EXPECT_FALSE(parse_utc("2026-02-31T00:00:00Z"));       // 31 February
  EXPECT_FALSE(parse_utc("2025-02-29T00:00:00Z"));       // not a leap year
  EXPECT_TRUE(parse_utc("2024-02-29T00:00:00Z"));
  EXPECT_FALSE(parse_utc("2026-03-01T24:00:00Z"));
  EXPECT_FALSE(parse_utc("2026-3-01T08:00:00Z"));        // every field has its digits
  EXPECT_FALSE(parse_utc("2026-03-01T08:00:5Z"));
  EXPECT_FALSE(parse_utc("2026-03-01T08:00:00Z "));      // nothing after the zone
  EXPECT_FALSE(parse_utc(""));
  EXPECT_FALSE(parse_utc("yesterday"));
}

TEST(UtcTime, ALeapSecondCountsIntoTheNextMinute) {
  EXPECT_DOUBLE_EQ(*parse_utc("2016-12-31T23:59:60Z"), *parse_utc("2017-01-01T00:00:00Z"));
}

TEST(UtcTime, AHundredThousandDigitFractionIsRefusedAtOnceWithAShortMessage) {
  // The bug of issue 21: a recursive regex over such a fraction overflowed the stack.
  const std::string text = "2026-03-01T08:00:00." + std::string(100000, '1') + "Z";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(parse_utc(text));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(100));
  const std::string message = utc_refusal(text);
  EXPECT_LT(message.size(), 200u);
  EXPECT_NE(message.find("(100021 characters)"), std::string::npos) << message;
  EXPECT_EQ(utc_refusal("yesterday").rfind("'yesterday' is not an ISO 8601 UTC time", 0), 0u);
}
