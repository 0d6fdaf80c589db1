#pragma once
// The prediction cache: one small file per result in a folder, named by a hash of the full key
// (treatment, every parameter, fidelity, engine version, model source) and holding the key itself, so that a
// rerun reuses what was computed, an interrupted run resumes where it stopped, and a changed
// parameter (a different key) is never served an old result. Entries are written with core's
// write_file_replacing, so a run killed mid-write leaves no half entry.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace draftlab::scenario {

// Canonical key text: "name=value" lines sorted by name (std::map order).
std::string cache_key(const std::map<std::string, std::string>& parts);
// A number as key text: shortest round-trip form, so 0.1 and 0.10 give the same key.
std::string key_number(double v);

// A hash of the DEM engine's and the scenarios' source files (generated at build time): part of
// every bed and prediction key, so a changed engine or scenario never reuses an old result or bed,
// even under the same version number.
std::string model_source_id();

// FNV-1a 64-bit hash as 16 hex digits (Fowler, Noll, Vo; used only to name files).
std::string fnv1a_hex(const std::string& text);

class PredictionCache {
 public:
  explicit PredictionCache(std::filesystem::path dir);
  std::optional<std::map<std::string, double>> find(const std::string& key) const;
  void store(const std::string& key, const std::map<std::string, double>& values) const;
  std::filesystem::path entry_path(const std::string& key) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace draftlab::scenario
