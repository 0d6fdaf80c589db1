// The cache keys' model source hash (dem/scenario/model_source_id.cmake): the same sources give the
// same id wherever the tree lies, and a one-character change in any source gives another, so a
// cached bed or draft is never served to a build whose physics code differs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/scenario/cache.hpp"
#include "child.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kScratch = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "model_source_id";

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::trunc) << text;
}

// Runs the build's script over ROOT's files a.cpp and sub/b.hpp; returns the id it wrote.
std::string id_of(const fs::path& root, const std::string& files = "sub/b.hpp|a.cpp") {
  const fs::path out = root / "id.cpp";
  const auto r = draftlab::testing::run_process(
      DRAFTLAB_CMAKE, {"-DROOT=" + root.string(), "-DFILES=" + files, "-DOUT=" + out.string(), "-P",
                       (fs::path(DRAFTLAB_SOURCE_DIR) / "dem/scenario/model_source_id.cmake").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  const std::string text = draftlab::testing::slurp_file(out.string());
  const auto q = text.find("return \"");
  return q == std::string::npos ? "" : text.substr(q + 8, 16);
}

}  // namespace

TEST(ModelSourceId, SameSourcesSameIdAndAnyChangeAnother) {
  fs::remove_all(kScratch);
  for (const char* tree : {"one", "two"}) {
    write(kScratch / tree / "a.cpp", "double hertz();\n");
    write(kScratch / tree / "sub/b.hpp", "#pragma once\n");
  }
  const std::string id = id_of(kScratch / "one");
  EXPECT_EQ(id.size(), 16u);
  EXPECT_EQ(id_of(kScratch / "two"), id);                   // another folder, same files
  EXPECT_EQ(id_of(kScratch / "two", "a.cpp|sub/b.hpp"), id);  // listing order does not matter
  write(kScratch / "two" / "a.cpp", "double hertz();\n\n");
  EXPECT_NE(id_of(kScratch / "two"), id);
}

TEST(ModelSourceId, TheBuildsIdIsAHash) {
  const std::string id = draftlab::scenario::model_source_id();
  ASSERT_EQ(id.size(), 16u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
}
