#pragma once
// Shared pieces of the end-to-end live-logging tests: a profile on disk, msi-sim on a pty,
// the truth it wrote, and matching stored readings against that truth.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "child.hpp"
#include "scratch.hpp"

namespace draftlab::testing {

struct TruthRow {
  long seq = 0;
  double sent_at_s = 0.0;
  std::string kind;  // valid, frozen, garbage
  double kN = 0.0;
};

struct StoredReading {
  long run = 0;
  long sequence = 0;
  double received_at_s = 0.0;
  double kN = 0.0;
};

std::string write_file(const std::filesystem::path& path, const std::string& text);

// msi-sim --pty with a link that follows the pty, and a truth file; waits for the link.
std::unique_ptr<Child> start_sim(const std::filesystem::path& dir, const std::string& profile_json,
                                 const std::vector<std::string>& extra = {});

std::vector<TruthRow> read_truth(const std::filesystem::path& path);
// Non-garbage lines only: the ones that should become readings.
std::vector<TruthRow> valid_lines(const std::vector<TruthRow>& truth);
// Through `draftlab export --readings`.
std::vector<StoredReading> export_readings(const std::filesystem::path& db);

// Where in `lines` the readings start, if every reading matches consecutive lines exactly
// (same value; sent no later than received, and received within max_latency_s of sending).
std::optional<std::size_t> align(const std::vector<StoredReading>& readings, const std::vector<TruthRow>& lines,
                                 double max_latency_s = 0.5);

double now_s();

}  // namespace draftlab::testing
