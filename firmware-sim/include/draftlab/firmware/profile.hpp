#pragma once
// A simulation profile: what the dynamometer is pulled through, run by run, and how the link
// misbehaves. Read from JSON (format in docs/reference/formats.md, "Simulator profile").
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draftlab/msi/reading.hpp"

namespace draftlab::firmware {

struct Window {
  double at_s = 0.0;  // seconds after the run starts; negative: a fraction -at_s of the run's duration
  double duration_s = 0.0;
};

struct Faults {
  std::vector<Window> silence;  // no line is sent
  std::vector<Window> frozen;   // the last value is sent again and again
  double garbage_rate_hz = 0.0;  // malformed lines inserted between good ones
  bool stray_ff = false;         // a 0xFF byte before the first line (adapter power-up)
  bool split_writes = false;     // each line written in 1-3 pieces cut at random bytes
};

// The gross force the dynamometer feels during a run.
struct Truth {
  double steady_kN = 0.0;
  double noise_sd_kN = 0.0;       // Gaussian, independent per reading
  double spike_rate_hz = 0.0;     // vibration spikes: how often
  double spike_amplitude_kN = 0.0;  // and how big (0.5-1 x this, either sign)
  double start_transient_s = 0.0;  // linear ramp from transient_from_kN up to steady
  double stop_transient_s = 0.0;   // and back down at the end
  double transient_from_kN = 0.0;
};

struct RunProfile {
  std::string kind = "run";  // "run" or "rolling"
  std::optional<int> block;
  std::optional<double> speed_kph, rake_deg, depth_cm;
  double width_cm = 5.0;
  int replicate = 1;
  std::string note;
  std::optional<double> started_at_s;  // default: after the previous run and the gap
  double duration_s = 30.0;
  Truth truth;
  std::optional<Faults> faults;  // default: the profile's
  std::vector<std::pair<std::string, std::string>> extra;  // carried to the manifest
};

struct Profile {
  std::string file;
  double rate_hz = 10.0;
  std::string format = "string1";
  msi::Unit unit = msi::Unit::kN;
  msi::Mode mode = msi::Mode::gross;
  int decimals = 2;
  std::uint64_t seed = 1;
  double start_s = 1772352000.0;  // 2026-03-01T08:00:00Z
  double gap_s = 60.0;
  Faults faults;
  std::vector<RunProfile> runs;

  double run_start_s(std::size_t run) const;
  // Extra column names over all runs, in first-seen order.
  std::vector<std::string> extra_columns() const;
};

// Throws draftlab::InputError naming the file, the line (for JSON syntax errors) and the
// field path (e.g. "runs[2].truth.steady_kN").
Profile load_profile(const std::string& path);
Profile parse_profile(const std::string& json, const std::string& file_name);

// Faults named on the command line ("silence,frozen,garbage,stray-ff,split"), at fixed
// places in each run: silence from 40% of the run for 3 s, frozen from 65% for 3 s,
// garbage at 0.5 Hz. Throws InputError for an unknown name.
Faults faults_from_names(const std::string& names, Faults base = {});

}  // namespace draftlab::firmware
