#include "progress.hpp"

#include <unistd.h>

#include "draftlab/core/time.hpp"

namespace draftlab::app {

ProgressLine::ProgressLine(std::FILE* out) : out_(out && isatty(fileno(out)) ? out : nullptr) {}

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
