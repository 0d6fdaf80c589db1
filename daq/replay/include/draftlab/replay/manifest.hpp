#pragma once
// The replay manifest (DESIGN.md): CSV, one row per capture,
//   file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc
// plus optional replicate, format, unit, note, attained_depth_cm, run_order, and any column
// declared in a comment line "# extra-columns: a,b" (carried into the measured dataset).
// An undeclared column is an error: it is more often a typo than data.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/msi/reading.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::replay {

struct TimedBytes {
  double at_s = 0.0;
  std::string bytes;
};

struct ManifestRow {
  long line = 0;             // in the manifest
  std::string file;          // as written
  std::string capture_path;  // resolved against the manifest's folder
  std::string sidecar_path;  // NAME.times.csv when present, else empty
  store::RunInfo info;       // started_at_s from started_at_utc, or from the sidecar
  bool has_start_time = false;
  std::string format;
  msi::Unit unit = msi::Unit::kN;  // for the bare format
};

struct Manifest {
  std::string path;
  std::string text;  // as read
  std::vector<std::string> extra_columns;
  std::vector<ManifestRow> rows;
};

// Reads and validates everything (files exist, fields valid, sidecars well formed) before
// anything is stored. InputError names the file, line and field. A capture must lie under the
// manifest's folder, symbolic links resolved, unless allow_outside: a manifest copied from
// elsewhere must not pull in files it does not travel with.
Manifest read_manifest(const std::string& path, const std::string& default_format = "string1",
                       bool allow_outside = false);

// A capture's bytes in arrival chunks: from its sidecar, or without one at the nominal line
// rate from the row's start time (one chunk per line).
std::vector<TimedBytes> load_capture(const ManifestRow& row, double nominal_rate_hz);

}  // namespace draftlab::replay
