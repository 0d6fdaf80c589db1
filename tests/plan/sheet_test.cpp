// The run sheet read back: what `draftlab plan` writes (plan.hpp's to_csv) is what `log --plan`
// walks, row for row.
#include "draftlab/plan/sheet.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "draftlab/core/error.hpp"
#include "draftlab/plan/plan.hpp"

using namespace draftlab;
namespace fs = std::filesystem;

namespace {
fs::path write_sheet(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("draftlab-sheet-" + name + "-" + std::to_string(getpid()) + ".csv");
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(RunSheet, WhatThePlannerWritesReadsBackRowForRow) {
  plan::Levels levels;
  levels.blocks = 2;
  const auto rows = plan::make_plan(levels, 7);
  const auto path = write_sheet("roundtrip", plan::to_csv(rows));
  const auto sheet = plan::read_sheet(path.string());
  ASSERT_EQ(sheet.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(sheet[i].kind, rows[i].kind);
    EXPECT_EQ(sheet[i].run_order, std::to_string(rows[i].run_order));
    EXPECT_EQ(sheet[i].width_cm, rows[i].width_cm);
    if (rows[i].kind == "rolling") {
      EXPECT_FALSE(sheet[i].treatment);
      continue;
    }
    ASSERT_TRUE(sheet[i].treatment);
    EXPECT_EQ(sheet[i].treatment->block, rows[i].block);
    EXPECT_EQ(sheet[i].treatment->speed_kph, rows[i].speed_kph);
    EXPECT_EQ(sheet[i].treatment->rake_deg, rows[i].rake_deg);
    EXPECT_EQ(sheet[i].treatment->depth_cm, rows[i].depth_cm);
  }
  EXPECT_EQ(plan::label(sheet[0]), "rolling resistance (tine lifted)");
  fs::remove(path);
}

TEST(RunSheet, ABadKindNamesTheFileLineAndColumn) {
  const auto path = write_sheet("badkind", "run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm\n"
                                           "1,run,1,3,45,25,5\n2,dry,,,,,5\n");
  try {
    plan::read_sheet(path.string());
    FAIL() << "a kind that is neither run nor rolling was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().field, "kind");
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(RunSheet, ASheetWithoutRowsIsRefused) {
  const auto path = write_sheet("empty", "run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm\n");
  EXPECT_THROW(plan::read_sheet(path.string()), InputError);
  fs::remove(path);
}
