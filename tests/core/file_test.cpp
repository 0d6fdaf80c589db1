// Writing a whole file beside its target and renaming it over: the target is either the old
// file or the new one, never half of either, and no temporary is left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"

namespace fs = std::filesystem;
using draftlab::InputError;
using draftlab::write_file_replacing;

namespace {

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "core" / "tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST(WriteFileReplacing, CreatesAndReplacesAFileLeavingNoTemporary) {
  const auto dir = fresh_dir("replace");
  write_file_replacing(dir / "a.csv", "x\n1\n");
  EXPECT_EQ(slurp(dir / "a.csv"), "x\n1\n");
  write_file_replacing(dir / "a.csv", std::string("y\0z", 3));
  EXPECT_EQ(slurp(dir / "a.csv"), std::string("y\0z", 3));
  write_file_replacing(dir / "a.csv", "");
  EXPECT_EQ(slurp(dir / "a.csv"), "");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(WriteFileReplacing, AFileThatCannotBeCreatedLeavesTheOldOneAsItWas) {
  const auto dir = fresh_dir("cannot");
  write_file_replacing(dir / "keep.txt", "old");
  // A folder where the temporary should go does not exist: the target is never touched.
  EXPECT_THROW(write_file_replacing(dir / "missing" / "keep.txt", "new"), std::runtime_error);
  // With the option that named the file, the failure is the user's input (exit 2).
  try {
    write_file_replacing(dir / "missing" / "out.csv", "new", "--csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "--csv");
    EXPECT_EQ(e.where().file, (dir / "missing" / "out.csv").string());
  }
  EXPECT_EQ(slurp(dir / "keep.txt"), "old");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(WriteFileReplacing, AFailedRenameRemovesTheTemporary) {
  const auto dir = fresh_dir("rename");
  fs::create_directories(dir / "target_is_a_folder" / "inside");
  // rename(2) of a file over a non-empty folder fails (EISDIR): the write fails, the folder stays.
  EXPECT_THROW(write_file_replacing(dir / "target_is_a_folder", "text"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir / "target_is_a_folder" / "inside"));
  EXPECT_EQ(entries(dir), 1u);
}
