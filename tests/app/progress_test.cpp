// The command line's one progress display (app/progress.hpp): the text of the DEM's status line
// from the library's report, and nothing drawn where stderr is not a terminal.
#include "progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "draftlab/core/time.hpp"

namespace draftlab::app {
namespace {

scenario::DemProgress working() {
  scenario::DemProgress p;
  p.label = "[dem 2/24] 5 km/h, rake 30, depth 15 cm";
  p.bed = 1;
  p.beds = 2;
  p.stage = "tine";
  p.fraction = 0.405;  // shown truncated, as whole per cent
  p.elapsed_s = 182;   // 3 min 2 s
  return p;
}

TEST(ProgressLine, DemStatusLineReadsAsTheDemDrewIt) {
  auto p = working();
  EXPECT_EQ(dem_progress_text(p), "[dem 2/24] 5 km/h, rake 30, depth 15 cm: bed 1/2 tine 40 %, elapsed 3 min 2 s");
  p.remaining_s = 3900;  // 65 min
  EXPECT_EQ(dem_progress_text(p),
            "[dem 2/24] 5 km/h, rake 30, depth 15 cm: bed 1/2 tine 40 %, elapsed 3 min 2 s, ETA 1 h 5 min");
  p.remaining_s.reset();
  p.stage = "settle";
  p.stage_left_s = 41.6;  // rounds to 42 s
  EXPECT_EQ(dem_progress_text(p), "[dem 2/24] 5 km/h, rake 30, depth 15 cm: bed 1/2 settle 40 %, elapsed 3 min 2 s, "
                                  "settle done in about 42 s more");
  scenario::DemProgress done;
  done.label = p.label;
  done.done = true;
  done.wall_s = 301;
  done.bed_wall_s = 0;
  done.pass_wall_s = 301;
  EXPECT_EQ(dem_progress_text(done), "[dem 2/24] 5 km/h, rake 30, depth 15 cm: done in 5 min 1 s (beds 0 s, passes 5 min 1 s)");
}

TEST(ProgressLine, DurationsReadInTheLargestTwoUnits) {
  EXPECT_EQ(duration_text(0.4), "0 s");
  EXPECT_EQ(duration_text(59.6), "1 min 0 s");
  EXPECT_EQ(duration_text(3599), "59 min 59 s");
  EXPECT_EQ(duration_text(7260), "2 h 1 min");
}

TEST(ProgressLine, DrawsNothingOnAFile) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const ProgressLine line(f);
  EXPECT_FALSE(line.drawing());
  line.show("run 1:  50%");
  line.clear();
  EXPECT_STREQ(line.clear_prefix(), "");
  EXPECT_FALSE(dem_progress_line(f));  // no reports asked of the DEM at all
  EXPECT_EQ(std::ftell(f), 0);
  std::fclose(f);
}

// `draftlab log --status always` draws its two-line status into a pipe or file too. The bytes are
// ECMA-48's: CR, the text, EL (ESC [ K) to erase what a longer text left, LF, the second line, EL,
// CUU (ESC [ A) back up to the first line, CR; clearing draws two empty lines the same way.
TEST(ProgressLine, TwoLineStatusDrawnAlwaysEvenOnAFile) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const ProgressLine status(f, ProgressLine::When::always);
  EXPECT_TRUE(status.drawing());
  status.show_two("run 3/24", "12.5 kN");
  status.clear_two();
  std::rewind(f);
  char buf[128] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  EXPECT_EQ(std::string(buf, n), "\rrun 3/24\x1b[K\n12.5 kN\x1b[K\x1b[A\r\r\x1b[K\n\x1b[K\x1b[A\r");
  std::fclose(f);
  EXPECT_FALSE(ProgressLine(nullptr, ProgressLine::When::always).drawing());  // --status never
}

}  // namespace
}  // namespace draftlab::app
