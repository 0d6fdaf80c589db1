#pragma once
// The command line's one progress display: a status line on a terminal, redrawn in place.
// Libraries report where they stand through callbacks (scenario::DemProgress, fractions done);
// only this file writes terminal control sequences.
#include <cstdio>
#include <string>

#include "draftlab/scenario/dem_model.hpp"

namespace draftlab::app {

class ProgressLine {
 public:
  // terminal: draws on out only when it is a terminal; on a file or a pipe every call is a no-op,
  // so captured output holds results, not redraws. always: draws wherever out goes (a user who
  // watches a log through a pipe, `draftlab log --status always`).
  enum class When { terminal, always };
  explicit ProgressLine(std::FILE* out = stderr, When when = When::terminal);
  bool drawing() const { return out_ != nullptr; }
  void show(const std::string& text) const;  // replaces the line
  // A status of two lines, redrawn in place: the cursor is left at the start of the first.
  void show_two(const std::string& first, const std::string& second) const;
  void clear_two() const;
  // Before a line of results: the status line is cleared so the text starts at its column 0.
  // "" when not drawing, so it can prefix any message.
  const char* clear_prefix() const { return out_ ? "\r\x1b[K" : ""; }
  void clear() const;

 private:
  std::FILE* out_ = nullptr;
};

// "[dem 2/24] 5 km/h, rake 30, depth 15 cm: bed 1/2 tine 40 %, elapsed 3 min 2 s, ETA 1 h 5 min",
// or at the end of a treatment "...: done in 5 min 1 s (beds 0 s, passes 5 min 1 s)".
std::string dem_progress_text(const scenario::DemProgress& progress);

// The DEM's progress on out's status line; empty (no reports asked for) when out is not a terminal.
scenario::DemProgressCallback dem_progress_line(std::FILE* out = stderr);

}  // namespace draftlab::app
