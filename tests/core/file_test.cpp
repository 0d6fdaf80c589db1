// Writing a whole file beside its target and renaming it over: the target is either the old
// file or the new one, never half of either, and no temporary is left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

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

// flock(2): a lock belongs to its open file description, so two FileLock objects in one process
// exclude each other as two processes do, and the kernel drops a lock when its holder dies.
TEST(FileLock, OneHolderAtATimeAndReleasedWhenTheObjectGoes) {
  const auto dir = fresh_dir("lock");
  const auto file = dir / "job.lock";
  {
    auto first = draftlab::FileLock::try_take(file);
    ASSERT_TRUE(first.has_value());
    EXPECT_FALSE(draftlab::FileLock::try_take(file).has_value());
    draftlab::FileLock moved = std::move(*first);  // the lock travels with the object
    first.reset();
    EXPECT_FALSE(draftlab::FileLock::try_take(file).has_value());
  }
  EXPECT_TRUE(draftlab::FileLock::try_take(file).has_value());
  const draftlab::FileLock waited = draftlab::FileLock::wait(file);  // free: no wait
  EXPECT_FALSE(draftlab::FileLock::try_take(file).has_value());
}

TEST(FileLock, AKilledHolderLeavesNoStaleLock) {
  const auto dir = fresh_dir("lock_killed");
  const auto file = dir / "bed.lock";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const auto held = draftlab::FileLock::try_take(file);
    const char c = held ? 'y' : 'n';
    (void)!::write(ready[1], &c, 1);
    ::pause();  // held until killed
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_EQ(c, 'y');
  EXPECT_FALSE(draftlab::FileLock::try_take(file).has_value());  // the child holds it
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(draftlab::FileLock::try_take(file).has_value());
}
