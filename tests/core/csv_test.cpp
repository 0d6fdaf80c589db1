#include <gtest/gtest.h>

#include "draftlab/core/csv.hpp"

namespace csv = draftlab::csv;
using draftlab::InputError;

TEST(Csv, SplitsQuotedFields) {
  auto f = csv::split_record(R"(a, "b,c" ,"d""e")");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0], "a");
  EXPECT_EQ(f[1], "b,c");
  EXPECT_EQ(f[2], "d\"e");
  EXPECT_EQ(csv::escape("b,c"), "\"b,c\"");
}

TEST(Csv, SkipsCommentsAndRemembersLines) {
  auto t = csv::parse("# meta\nx,y\n1,2\n\n3,4\n", "t.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.row_lines[0], 3);
  EXPECT_EQ(t.row_lines[1], 5);
  EXPECT_DOUBLE_EQ(t.number(1, 1), 4.0);
}

TEST(Csv, NonNumericCellNamesFileLineAndColumn) {
  auto t = csv::parse("block,speed_kph,rake_deg,depth_cm\n1,3,30,15\n1,fast,30,15\n", "m.csv");
  try {
    csv::read_treatments(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "m.csv");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().field, "speed_kph");
  }
}

TEST(Csv, MissingColumnIsNamed) {
  auto t = csv::parse("block,speed_kph,depth_cm\n1,3,15\n", "m.csv");
  try {
    csv::read_treatments(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "rake_deg");
  }
}

// The thesis's Appendix B has 96 runs: 4 blocks x 2 speeds x 4 rakes x 3 depths.
TEST(Csv, ReadsTheThesisAppendixB) {
  auto t = csv::read_file(DRAFTLAB_SOURCE_DIR "/data/thesis/thesis_appendix_b_specific_draft.csv");
  auto treatments = csv::read_treatments(t);
  EXPECT_EQ(treatments.size(), 96u);
  EXPECT_DOUBLE_EQ(treatments.front().width_cm, 5.0);
}
