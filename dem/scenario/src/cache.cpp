#include "draftlab/scenario/cache.hpp"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "draftlab/core/file.hpp"

namespace draftlab::scenario {

std::string cache_key(const std::map<std::string, std::string>& parts) {
  std::string out;
  for (const auto& [name, value] : parts) {
    if (name.find_first_of("=\n") != std::string::npos || value.find('\n') != std::string::npos)
      throw std::invalid_argument("cache key part '" + name + "' holds '=' or a newline");
    out += name + "=" + value + "\n";
  }
  return out;
}

std::string key_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {
// The entry's key is read back line by line up to "--": a key not ending in a newline (not made
// by cache_key) would run into that line and never be found again.
void check_key(const std::string& key) {
  if (key.empty() || key.back() != '\n') throw std::invalid_argument("cache keys are made by cache_key()");
}
}  // namespace

PredictionCache::PredictionCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::filesystem::path PredictionCache::entry_path(const std::string& key) const {
  return dir_ / (fnv1a_hex(key) + ".txt");
}

// Entry layout: the key's lines, a line "--", then "name=value" lines of the result.
std::optional<std::map<std::string, double>> PredictionCache::find(const std::string& key) const {
  check_key(key);
  std::ifstream in(entry_path(key));
  if (!in) return std::nullopt;
  std::string stored_key, line;
  while (std::getline(in, line) && line != "--") stored_key += line + "\n";
  if (stored_key != key) return std::nullopt;  // a hash collision or a foreign file: not ours
  std::map<std::string, double> values;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) return std::nullopt;
    double v = 0;
    const char* b = line.data() + eq + 1;
    const auto r = std::from_chars(b, line.data() + line.size(), v);
    if (r.ec != std::errc() || r.ptr != line.data() + line.size()) return std::nullopt;
    values[line.substr(0, eq)] = v;
  }
  return values;
}

void PredictionCache::store(const std::string& key, const std::map<std::string, double>& values) const {
  check_key(key);
  std::filesystem::create_directories(dir_);
  std::string text = key + "--\n";
  for (const auto& [name, v] : values) text += name + "=" + key_number(v) + "\n";
  write_file_replacing(entry_path(key), text);
}

}  // namespace draftlab::scenario
