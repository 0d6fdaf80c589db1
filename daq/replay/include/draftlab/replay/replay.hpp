#pragma once
// Replays recorded captures through the live logger's path into the store (parser, stream
// health, stored events: serial::RecordedStream): one session per manifest, one run per row,
// all in one transaction (a failure stores nothing). Replaying the
// same captures with the same options again stores nothing new.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/replay/manifest.hpp"
#include "draftlab/serial/watchdog.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::replay {

enum class Rate { max, realtime };

struct Options {
  Rate rate = Rate::max;
  double nominal_rate_hz = 10.0;  // captures without a sidecar
  // The stream-health policy's settings, the live logger's (its defaults unless given).
  serial::WatchdogConfig health;
  double ingested_at_s = 0.0;  // the session's start: when the replay ran
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct RunResult {
  store::Id run = 0;
  std::string file;
  std::uint64_t lines = 0, readings = 0, rejected = 0;
  std::uint64_t frozen_events = 0;  // frozen stretches flagged (their readings stay stored)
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
