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

// CSV as spreadsheets save it. Each case is the same two-run table; the expected values are
// the ones written in it.
TEST(Csv, ReadsTheDialectsSpreadsheetsWrite) {
  const std::string plain = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n1,3,30,15,0.42\n2,5,45,25,1.5\n";
  const std::vector<std::pair<std::string, std::string>> dialects = {
      {"plain", plain},
      {"UTF-8 byte-order mark (Excel 'CSV UTF-8')", "\xEF\xBB\xBF" + plain},
      {"';' and decimal commas (Excel in a decimal-comma locale)",
       "block;speed_kph;rake_deg;depth_cm;measured_kN_per_cm\r\n1;3;30;15;0,42\r\n2;5;45;25;1,5\r\n"},
      {"BOM, ';', decimal commas and capitalised names",
       "\xEF\xBB\xBF" "Block;Speed_kph;Rake_deg;Depth_cm;Measured_kN_per_cm\n1;3;30;15;0,42\n2;5;45;25;1,5\n"},
      {"tab-separated", "block\tspeed_kph\trake_deg\tdepth_cm\tmeasured_kN_per_cm\n1\t3\t30\t15\t0.42\n2\t5\t45\t25\t1.5\n"},
  };
  for (const auto& [name, text] : dialects) {
    auto t = csv::parse(text, "d.csv");
    const auto treatments = csv::read_treatments(t);
    ASSERT_EQ(treatments.size(), 2u) << name;
    EXPECT_EQ(treatments[0].block, 1) << name;  // a BOM used to hide the block column
    EXPECT_EQ(treatments[1].block, 2) << name;
    EXPECT_EQ(treatments[1].depth_cm, 25.0) << name;
    EXPECT_DOUBLE_EQ(t.number(0, t.require_column("measured_kN_per_cm")), 0.42) << name;
    EXPECT_DOUBLE_EQ(t.number(1, t.require_column("measured_kN_per_cm")), 1.5) << name;
  }
}

TEST(Csv, NaAndEmptyCellsAreMissingNotZero) {
  // (A line that starts with '#' is a comment, so Excel's #N/A is shown in the second column.)
  auto t = csv::parse("note,x_kN\na,NA\nb,\nc,N/A\nd,#N/A\ne,NaN\n\"1,5\",2.5\n", "m.csv");
  for (std::size_t r = 0; r < 5; ++r) {
    EXPECT_TRUE(t.missing(r, 1)) << r;
    EXPECT_FALSE(t.optional_number(r, 1)) << r;
    EXPECT_THROW(t.number(r, 1), InputError) << r;
  }
  EXPECT_EQ(*t.optional_number(5, 1), 2.5);
  EXPECT_EQ(t.cell(5, 0), "1,5");  // a ',' file's quoted text keeps its comma
  try {
    t.number(0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.csv:2: field 'x_kN': the value is missing ('NA')"), std::string::npos)
        << e.what();
  }
  // A missing block is no block, as an empty one.
  auto b = csv::parse("block,speed_kph,rake_deg,depth_cm\nNA,3,30,15\n", "b.csv");
  EXPECT_EQ(csv::read_treatments(b)[0].block, 0);
}

TEST(Csv, MissingColumnMessageShowsTheHeaderAsRead) {
  auto t = csv::parse("blok;speed_kph;rake_deg;depth_cm\n1;3;30;15\n", "m.csv");
  try {
    t.require_column("block");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"blok\", \"speed_kph\", \"rake_deg\", \"depth_cm\""), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("field 'block'"), std::string::npos) << e.what();
  }
}

TEST(Csv, NumbersAreFiniteAndInTheirUnitsRange) {
  EXPECT_FALSE(csv::parse_finite("nan"));
  EXPECT_FALSE(csv::parse_finite("inf"));
  EXPECT_FALSE(csv::parse_finite("1e999"));
  EXPECT_FALSE(csv::parse_finite("3 kN"));
  EXPECT_FALSE(csv::parse_finite("+-3"));
  EXPECT_EQ(*csv::parse_finite("+2.5"), 2.5);
  EXPECT_FALSE(csv::parse_integer("1.5"));
  auto t = csv::parse("measured_kN_per_cm,other\n1e300,1e300\n0.5,1e11\n", "m.csv");
  EXPECT_THROW(t.number(0, 0), InputError);
  EXPECT_THROW(t.number(0, 1), InputError);  // beyond 1e12, whatever the unit
  EXPECT_EQ(t.number(1, 0), 0.5);
  EXPECT_EQ(t.number(1, 1), 1e11);
}
