// ISO 8601 UTC <-> epoch seconds. 2026-03-01T00:00:00Z is 1772323200 s after the epoch
// (20513 days x 86400 s; `date -u -d 2026-03-01 +%s`).
#include <gtest/gtest.h>

#include "draftlab/store/time.hpp"

using namespace draftlab::store;

TEST(UtcTime, FormatsAndParsesMilliseconds) {
  EXPECT_EQ(format_utc(1772323200.125), "2026-03-01T00:00:00.125Z");
  EXPECT_DOUBLE_EQ(*parse_utc("2026-03-01T00:00:00.125Z"), 1772323200.125);
  EXPECT_DOUBLE_EQ(*parse_utc("2026-03-01 00:00:00Z"), 1772323200.0);
}

TEST(UtcTime, RejectsWhatIsNotUtc) {
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00"));        // no zone: ambiguous
  EXPECT_FALSE(parse_utc("2026-03-01T00:00:00+02:00"));  // only Z is accepted
  EXPECT_FALSE(parse_utc("2026-02-31T00:00:00Z"));
  EXPECT_FALSE(parse_utc("yesterday"));
}
