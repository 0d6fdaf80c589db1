#pragma once
// Replays recorded captures through the same parser into the store: one session per
// manifest, one run per row, all in one transaction (a failure stores nothing). Replaying the
// same captures with the same options again stores nothing new.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/msi/monitor.hpp"
#include "draftlab/replay/manifest.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::replay {

enum class Rate { max, realtime };

struct Options {
  Rate rate = Rate::max;
  double nominal_rate_hz = 10.0;  // captures without a sidecar
  msi::MonitorOptions monitor;
  double ingested_at_s = 0.0;  // the session's start: when the replay ran
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct RunResult {
  store::Id run = 0;
  std::string file;
  std::uint64_t lines = 0, readings = 0, rejected = 0, frozen_dropped = 0;
};

struct Result {
  store::Id session = 0;
  bool already_stored = false;  // the same captures were replayed before: nothing stored
  std::vector<RunResult> runs;
};

Result replay(const Manifest& manifest, store::Store& store, const Options& options);

// FNV-1a over what each row stores (kind, treatment, start time, format, unit, note, extra
// columns), the bytes of every capture and sidecar, and the options that change results; not
// over the manifest's text, so a reworded manifest of the same captures is recognised.
std::string fingerprint(const Manifest& manifest, const Options& options);

}  // namespace draftlab::replay
