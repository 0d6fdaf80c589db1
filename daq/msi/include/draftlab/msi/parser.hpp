#pragma once
// Byte-at-a-time framing state machine over a pluggable line format. Feed it bytes as the
// port or the capture delivers them, split anywhere; it yields one Outcome per line.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "draftlab/msi/format.hpp"
#include "draftlab/msi/reading.hpp"

namespace draftlab::msi {

struct Counts {
  std::uint64_t bytes = 0;
  std::uint64_t lines = 0;
  std::uint64_t readings = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};
  std::uint64_t rejected_total() const;
};

class Parser {
 public:
  explicit Parser(std::unique_ptr<LineFormat> format);
  explicit Parser(std::string_view format_name = kDefaultFormat, FormatOptions options = {});

  // One byte in; at most one outcome out (the line this byte completed or refused).
  std::optional<Outcome> push(std::uint8_t byte);
  // Many bytes; `sink` is called for each outcome, in order.
  void feed(std::span<const std::uint8_t> bytes, const std::function<void(Outcome&&)>& sink);
  void feed(std::string_view bytes, const std::function<void(Outcome&&)>& sink);

  // The stream restarted (port reopened, reconnect, new capture): whatever was pending is a
  // partial line, and the next complete line is discarded as a possible fragment.
  std::optional<Outcome> restart();
  // The stream ended: whatever was pending is a partial line.
  std::optional<Outcome> finish();

  const Counts& counts() const { return counts_; }
  const LineFormat& format() const { return *format_; }
  std::uint64_t offset() const { return offset_; }

 private:
  enum class State { hunting, in_line, discarding };
  Outcome complete(std::string raw, std::string_view content);
  Outcome reject(RejectReason reason, std::string detail, std::string raw);
  // `is_line`: false for stray bytes between frames, which are no line and so are never the
  // discarded first line.
  Outcome count(Outcome&& outcome, bool is_line = true);

  std::unique_ptr<LineFormat> format_;
  Framing framing_;
  State state_;
  std::string buffer_;  // raw bytes of the pending line or pending stray bytes
  bool after_end_ = false;  // the last byte completed a frame (a trailer byte may follow)
  bool discard_next_ = true;
  std::uint64_t offset_ = 0;
  Counts counts_;
};

}  // namespace draftlab::msi
