#pragma once
// From a run's truth to the bytes a display would send, and the truth of every line.
#include <cstdint>
#include <string>
#include <vector>

#include "draftlab/firmware/profile.hpp"

namespace draftlab::firmware {

// Bytes the port delivers at once, and when.
struct Chunk {
  double at_s = 0.0;  // epoch seconds, UTC
  std::string bytes;
};

// What one line on the wire was.
struct TruthLine {
  enum class Kind { valid, garbage, frozen };
  std::uint64_t line = 0;  // 1-based in the stream
  double sent_at_s = 0.0;  // when its last byte left
  std::uint64_t end_offset = 0;
  double kN = 0.0;          // the value printed (valid and frozen lines)
  Kind kind = Kind::valid;
  std::string bytes;
};
const char* to_string(TruthLine::Kind kind);

struct RunStream {
  std::vector<Chunk> chunks;
  std::vector<TruthLine> lines;
  double started_at_s = 0.0;
  double ended_at_s = 0.0;
};

// Deterministic for a given profile and run index (each run has its own random stream).
RunStream render_run(const Profile& profile, std::size_t run);

// The value printed for `kN` in the profile's unit and decimals, as kN (the quantised truth).
double quantised_kN(const Profile& profile, double kN);

}  // namespace draftlab::firmware
