#include "draftlab/firmware/capture.hpp"

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <fstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/firmware/generate.hpp"
#include "draftlab/firmware/sink.hpp"
#include "draftlab/msi/reading.hpp"

namespace draftlab::firmware {

namespace {

using csv::number_field;

// Fields joined by commas, built by appending (GCC 12 warns falsely on chains of operator+).
std::string join(std::initializer_list<std::string> fields) {
  std::string out;
  bool first = true;
  for (const auto& f : fields) {
    if (!first) out.push_back(',');
    out.append(f);
    first = false;
  }
  return out;
}

void write_text(const std::filesystem::path& path, const std::string& text) { write_file_replacing(path, text); }

}  // namespace

std::string write_capture(const Profile& profile, const std::string& directory) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const auto extras = profile.extra_columns();
  std::string manifest;
  if (!extras.empty()) {
    manifest += "# extra-columns: ";
    for (std::size_t i = 0; i < extras.size(); ++i) {
      if (i) manifest.push_back(',');
      manifest.append(extras[i]);
    }
    manifest += "\n";
  }
  manifest += "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,replicate,started_at_utc,format,unit,note";
  for (const auto& e : extras) {
    manifest.push_back(',');
    manifest.append(e);
  }
  manifest += "\n";
  std::string truth =
      "file,kind,steady_kN,noise_sd_kN,spike_rate_hz,spike_amplitude_kN,start_transient_s,stop_transient_s,"
      "transient_from_kN,lines,valid_lines,garbage_lines,frozen_lines\n";

  for (std::size_t i = 0; i < profile.runs.size(); ++i) {
    const auto& run = profile.runs[i];
    char stem[32];
    std::snprintf(stem, sizeof stem, "run_%03zu", i + 1);
    const std::string cap = std::string(stem) + ".cap";
    const auto rendered = render_run(profile, i);
    {
      FileSink sink((fs::path(directory) / cap).string());
      stream(rendered.chunks, sink, Pacing::as_fast_as_possible);
    }
    std::string times = "offset,received_at_utc\n";
    std::uint64_t offset = 0;
    for (const auto& c : rendered.chunks) {
      times += join({std::to_string(offset), format_utc(c.at_s)}) + "\n";
      offset += c.bytes.size();
    }
    write_text(fs::path(directory) / (std::string(stem) + ".times.csv"), times);
    std::string lines = "line,sent_at_utc,end_offset,kind,kN\n";
    std::size_t valid = 0, garbage = 0, frozen = 0;
    for (const auto& l : rendered.lines) {
      lines += join({std::to_string(l.line), format_utc(l.sent_at_s), std::to_string(l.end_offset),
                     to_string(l.kind), l.kind == TruthLine::Kind::garbage ? "" : number_field(l.kN)}) +
               "\n";
      valid += l.kind == TruthLine::Kind::valid;
      garbage += l.kind == TruthLine::Kind::garbage;
      frozen += l.kind == TruthLine::Kind::frozen;
    }
    write_text(fs::path(directory) / (std::string(stem) + ".truth.csv"), lines);

    const bool rolling = run.kind == "rolling";
    manifest += join({cap, run.kind, rolling || !run.block ? "" : std::to_string(*run.block),
                      rolling ? "" : number_field(run.speed_kph), rolling ? "" : number_field(run.rake_deg),
                      rolling ? "" : number_field(run.depth_cm), number_field(run.width_cm),
                      std::to_string(run.replicate), format_utc(rendered.started_at_s), profile.format,
                      std::string(msi::to_string(profile.unit)), csv::escape(run.note)});
    for (const auto& e : extras) {
      std::string value;
      for (const auto& [name, v] : run.extra)
        if (name == e) value = v;
      manifest.push_back(',');
      manifest.append(csv::escape(value));
    }
    manifest += "\n";
    const auto& t = run.truth;
    truth += join({cap, run.kind, number_field(t.steady_kN), number_field(t.noise_sd_kN),
                   number_field(t.spike_rate_hz), number_field(t.spike_amplitude_kN),
                   number_field(t.start_transient_s), number_field(t.stop_transient_s),
                   number_field(t.transient_from_kN), std::to_string(rendered.lines.size()),
                   std::to_string(valid), std::to_string(garbage), std::to_string(frozen)}) +
             "\n";
  }
  const auto manifest_path = fs::path(directory) / "manifest.csv";
  write_text(manifest_path, manifest);
  write_text(fs::path(directory) / "truth.csv", truth);
  return manifest_path.string();
}

}  // namespace draftlab::firmware
