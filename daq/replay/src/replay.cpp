#include "draftlab/replay/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "draftlab/msi/format.hpp"
#include "draftlab/serial/stream_health.hpp"

namespace draftlab::replay {

namespace {

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void add(std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
    h ^= 0xff;  // separator, so ("ab","c") and ("a","bc") differ
    h *= 0x100000001b3ull;
  }
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string fingerprint(const Manifest& manifest, const Options& options) {
  // What a row means, not how the manifest spells it: comments, line endings, quoting, column
  // order, row order and the capture's path leave the fingerprint alone; a byte of a capture or
  // a changed treatment changes it.
  std::vector<std::uint64_t> row_hashes;
  for (const auto& row : manifest.rows) {
    Fnv f;
    const auto& i = row.info;
    char fields[400];
    std::snprintf(fields, sizeof fields, "%s|%d|%.17g|%.17g|%.17g|%.17g|%d|%.17g|%d", i.kind.c_str(),
                  i.block.value_or(-1), i.speed_kph.value_or(-1), i.rake_deg.value_or(-1), i.depth_cm.value_or(-1),
                  i.width_cm, i.replicate, i.started_at_s, static_cast<int>(row.unit));
    f.add(fields);
    f.add(row.format);
    f.add(i.note);
    auto extras = i.extras;
    std::sort(extras.begin(), extras.end());
    for (const auto& [name, value] : extras) {
      f.add(name);
      f.add(value);
    }
    f.add(file_bytes(row.capture_path));
    f.add(row.sidecar_path.empty() ? "" : file_bytes(row.sidecar_path));
    row_hashes.push_back(f.h);
  }
  std::sort(row_hashes.begin(), row_hashes.end());
  Fnv f;
  f.add("replay-v2");
  for (auto h : row_hashes) f.add(std::string_view(reinterpret_cast<const char*>(&h), sizeof h));
  const auto& h = options.health;
  char opts[240];
  std::snprintf(opts, sizeof opts, "health1|%.17g|%lld|%lld|%.17g|%lld|%lld|%d|%lld", options.nominal_rate_hz,
                h.line_interval ? static_cast<long long>(h.line_interval->count()) : -1LL,
                static_cast<long long>(h.fallback_interval.count()), h.dropout_factor,
                static_cast<long long>(h.min_dropout.count()), static_cast<long long>(h.frozen_after.count()),
                h.garbage_lines, static_cast<long long>(h.garbage_window.count()));
  f.add(opts);
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

Result replay(const Manifest& manifest, store::Store& store, const Options& options) {
  Result result;
  const auto print = fingerprint(manifest, options);
  store.commit();
  if (auto s = store.session_with_fingerprint(print)) {
    result.session = s->id;
    result.already_stored = true;
    return result;
  }
  try {
    result.session = store.begin_session("replay " + manifest.path, "", options.ingested_at_s, print);
    std::size_t done = 0;
    for (const auto& row : manifest.rows) {
      const auto chunks = load_capture(row, options.nominal_rate_hz);
      const store::Id run = store.begin_run(result.session, row.info);
      serial::RecordedStream ingest(store, run, msi::make_format(row.format, {row.unit}), options.health);
      const auto wall_start = std::chrono::steady_clock::now();
      const double t0 = chunks.empty() ? 0.0 : chunks.front().at_s;
      for (const auto& c : chunks) {
        if (options.rate == Rate::realtime)
          std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                         std::chrono::duration<double>(c.at_s - t0)));
        ingest.bytes(c.at_s, c.bytes);
      }
      const double ended = chunks.empty() ? row.info.started_at_s : chunks.back().at_s;
      ingest.finish(ended);
      store.end_run(run, ended);
      const auto& counts = ingest.counts();
      result.runs.push_back({run, row.file, counts.lines, static_cast<std::uint64_t>(ingest.stored_readings()),
                             counts.rejected_total(), static_cast<std::uint64_t>(ingest.frozen_events())});
      if (options.progress) options.progress(++done, manifest.rows.size());
    }
    store.commit();
  } catch (...) {
    store.rollback();
    throw;
  }
  return result;
}

}  // namespace draftlab::replay
