#pragma once
// Shared by the end-to-end tests of replay: temporary folders and file reading.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace replay_test {

inline std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "replay" / "tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace replay_test
