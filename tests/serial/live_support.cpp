#include "live_support.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/time.hpp"
#include "run_process.hpp"

namespace draftlab::testing {

namespace fs = std::filesystem;

std::string write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::unique_ptr<Child> start_sim(const fs::path& dir, const std::string& profile_json,
                                 const std::vector<std::string>& extra) {
  const std::string profile = write_file(dir / "profile.json", profile_json);
  std::vector<std::string> args = {"--pty", "--profile", profile, "--link", (dir / "usb-MSI_8000-if00").string(),
                                   "--truth", (dir / "truth.csv").string(), "--baud", "115200"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto sim = std::make_unique<Child>(DRAFTLAB_MSI_SIM, args);
  if (!wait_until([&] { return fs::exists(dir / "usb-MSI_8000-if00"); }, std::chrono::seconds(10)))
    throw std::runtime_error("msi-sim did not create its pty: " + sim->err());
  return sim;
}

std::vector<TruthRow> read_truth(const fs::path& path) {
  const auto table = csv::read_file(path.string());
  const auto seq = table.require_column("seq"), sent = table.require_column("sent_at_s"),
             kind = table.require_column("kind"), kN = table.require_column("kN");
  std::vector<TruthRow> rows;
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    rows.push_back({table.integer(r, seq), table.number(r, sent), table.cell(r, kind),
                    table.optional_number(r, kN).value_or(0.0)});
  return rows;
}

std::vector<TruthRow> valid_lines(const std::vector<TruthRow>& truth) {
  std::vector<TruthRow> out;
  for (const auto& t : truth)
    if (t.kind != "garbage") out.push_back(t);
  return out;
}

std::vector<StoredReading> export_readings(const fs::path& db) {
  const fs::path out = db.string() + ".readings.csv";
  const auto r = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", out.string(), "--readings"});
  if (r.exit_status != 0) throw std::runtime_error("draftlab export failed: " + r.err);
  const auto table = csv::read_file(out.string());
  const auto run = table.require_column("run"), seq = table.require_column("sequence"),
             at = table.require_column("received_at_utc"), kN = table.require_column("kN");
  std::vector<StoredReading> rows;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto t = parse_utc(table.cell(i, at));
    if (!t) throw std::runtime_error("bad received_at_utc in export: " + table.cell(i, at));
    rows.push_back({table.integer(i, run), table.integer(i, seq), *t, table.number(i, kN)});
  }
  return rows;
}

std::optional<std::size_t> align(const std::vector<StoredReading>& readings, const std::vector<TruthRow>& lines,
                                 double max_latency_s) {
  if (readings.empty()) return std::nullopt;
  // The export rounds arrival times to the millisecond.
  constexpr double kTimeSlack_s = 0.002;
  auto fits = [&](const StoredReading& r, const TruthRow& t) {
    return std::fabs(r.kN - t.kN) < 1e-9 && t.sent_at_s <= r.received_at_s + kTimeSlack_s &&
           r.received_at_s - t.sent_at_s <= max_latency_s;
  };
  for (std::size_t start = 0; start + readings.size() <= lines.size(); ++start) {
    bool all = true;
    for (std::size_t k = 0; k < readings.size() && all; ++k) all = fits(readings[k], lines[start + k]);
    if (all) return start;
  }
  return std::nullopt;
}

}  // namespace draftlab::testing
