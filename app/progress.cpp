#include "progress.hpp"

#include <unistd.h>

#include "draftlab/core/time.hpp"

namespace draftlab::app {

ProgressLine::ProgressLine(std::FILE* out, When when)
    : out_(out && (when == When::always || isatty(fileno(out))) ? out : nullptr) {}

void ProgressLine::show(const std::string& text) const {
  if (!out_) return;
  // Carriage return, the text, then erase to the end of the line (ECMA-48 EL) for a shorter text.
  std::fprintf(out_, "\r%s\x1b[K", text.c_str());
  std::fflush(out_);
}

void ProgressLine::clear() const {
  if (!out_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
}

void ProgressLine::show_two(const std::string& first, const std::string& second) const {
  if (!out_) return;
  // Each line erased past its text (EL), then the cursor up one line (ECMA-48 CUU) and to column 0.
  std::fprintf(out_, "\r%s\x1b[K\n%s\x1b[K\x1b[A\r", first.c_str(), second.c_str());
  std::fflush(out_);
}

void ProgressLine::clear_two() const { show_two("", ""); }

std::string dem_progress_text(const scenario::DemProgress& p) {
  if (p.done)
    return p.label + ": done in " + duration_text(p.wall_s) + " (beds " + duration_text(p.bed_wall_s) +
           ", passes " + duration_text(p.pass_wall_s) + ")";
  std::string s = p.label + ": bed " + std::to_string(p.bed) + "/" + std::to_string(p.beds) + " " + p.stage + " " +
                  std::to_string(static_cast<int>(p.fraction * 100)) + " %, elapsed " + duration_text(p.elapsed_s);
  if (p.remaining_s) s += ", ETA " + duration_text(*p.remaining_s);
  if (p.stage_left_s) s += ", " + p.stage + " done in about " + duration_text(*p.stage_left_s) + " more";
  return s;
}

scenario::DemProgressCallback dem_progress_line(std::FILE* out) {
  const ProgressLine line(out);
  if (!line.drawing()) return {};
  return [line](const scenario::DemProgress& p) { line.show(dem_progress_text(p)); };
}

}  // namespace draftlab::app
