#include "scratch.hpp"

#include <fstream>

namespace draftlab::testing {

std::filesystem::path scratch_dir(const std::string& folder) {
  const auto d = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / folder;
  std::filesystem::create_directories(d);
  return d;
}

std::string scratch_file(const std::string& folder, const std::string& name, const std::string& content) {
  const auto p = scratch_dir(folder) / name;
  std::ofstream(p, std::ios::trunc) << content;
  return p.string();
}

std::filesystem::path fresh_database(const std::string& folder, const std::string& name) {
  const auto p = scratch_dir(folder) / (name + ".db");
  for (const char* suffix : {"", "-wal", "-shm", "-journal", ".lock"}) std::filesystem::remove(p.string() + suffix);
  return p;
}

std::filesystem::path fresh_scratch_dir(const std::string& folder) {
  std::filesystem::remove_all(std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / folder);
  return scratch_dir(folder);
}

}  // namespace draftlab::testing
