#include "draftlab/firmware/generate.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "draftlab/msi/format.hpp"

namespace draftlab::firmware {

const char* to_string(TruthLine::Kind kind) {
  switch (kind) {
    case TruthLine::Kind::valid: return "valid";
    case TruthLine::Kind::garbage: return "garbage";
    case TruthLine::Kind::frozen: return "frozen";
  }
  return "?";
}

namespace {

// Random numbers defined here rather than by <random>'s distributions, whose output differs
// between standard libraries: the same profile gives the same bytes everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }

 private:
  std::mt19937_64 engine_;
};

// 10 bits per byte at 9600 baud (8N1).
constexpr double kByteTime_s = 10.0 / 9600.0;

double in_window(const Window& w, double t, double duration) {
  const double at = w.at_s < 0 ? -w.at_s * duration : w.at_s;
  return t >= at && t < at + w.duration_s;
}

bool in_any(const std::vector<Window>& ws, double t, double duration) {
  for (const auto& w : ws)
    if (in_window(w, t, duration)) return true;
  return false;
}

double force_at(const Truth& truth, double t, double duration, Random& rng) {
  double base = truth.steady_kN;
  const double rise = truth.start_transient_s, fall = truth.stop_transient_s;
  if (rise > 0 && t < rise) base = truth.transient_from_kN + (truth.steady_kN - truth.transient_from_kN) * t / rise;
  if (fall > 0 && t > duration - fall)
    base = truth.transient_from_kN + (truth.steady_kN - truth.transient_from_kN) * std::max(0.0, duration - t) / fall;
  return base + truth.noise_sd_kN * rng.normal();
}

// A good line made bad in a way every format refuses: its digits turned to dashes, a byte
// outside printable ASCII inside it, or padding that makes it too long.
std::string corrupt(const std::string& line, const msi::Framing& framing, Random& rng) {
  std::string out = line;
  const std::size_t from = framing.start ? 1 : 0;
  std::size_t to = out.rfind(static_cast<char>(framing.end));  // keep the end byte (and a CR before LF)
  if (framing.end == '\n' && to > from && out[to - 1] == '\r') --to;
  switch (rng.below(3)) {
    case 0: {
      int digits = 0;
      for (std::size_t i = from; i < to; ++i)
        if (out[i] >= '0' && out[i] <= '9') {
          out[i] = '-';
          ++digits;
        }
      if (digits < 2) out.insert(from, "--");  // one dash could read as a sign
      break;
    }
    case 1:
      out.insert(from + rng.below(to - from), 1, static_cast<char>(0x80 + rng.below(0x7F)));
      break;
    default:
      out.insert(to, std::string(25, 'x'));
      break;
  }
  return out;
}

}  // namespace

double quantised_kN(const Profile& profile, double kN) {
  const double scale = std::pow(10.0, profile.decimals);
  const double displayed = std::round(kN / msi::kN_per_unit(profile.unit) * scale) / scale;
  return displayed * msi::kN_per_unit(profile.unit);
}

RunStream render_run(const Profile& profile, std::size_t run_index) {
  const RunProfile& run = profile.runs.at(run_index);
  const Faults& faults = run.faults ? *run.faults : profile.faults;
  const auto format = msi::make_format(profile.format);
  const auto framing = format->framing();
  Random rng(profile.seed * 0x9E3779B97F4A7C15ull + run_index + 1);
  Random fault_rng(profile.seed * 0xD1B54A32D192ED03ull + run_index + 1);

  RunStream out;
  out.started_at_s = profile.run_start_s(run_index);
  const double period = 1.0 / profile.rate_hz;
  const double scale = std::pow(10.0, profile.decimals);
  const double per_unit = msi::kN_per_unit(profile.unit);
  std::uint64_t offset = 0;
  std::uint64_t line_no = 0;

  auto emit = [&](const std::string& bytes, double at, TruthLine::Kind kind, double kN) {
    // Split writes: the port hands the reader pieces cut anywhere.
    std::size_t pieces = faults.split_writes ? 1 + fault_rng.below(3) : 1;
    std::vector<std::size_t> cuts;
    for (std::size_t i = 1; i < pieces; ++i) cuts.push_back(1 + fault_rng.below(bytes.size() - 1));
    std::sort(cuts.begin(), cuts.end());
    cuts.push_back(bytes.size());
    std::size_t from = 0;
    for (std::size_t cut : cuts) {
      if (cut <= from) continue;
      out.chunks.push_back({at + static_cast<double>(cut) * kByteTime_s, bytes.substr(from, cut - from)});
      from = cut;
    }
    offset += bytes.size();
    out.lines.push_back({++line_no, at + static_cast<double>(bytes.size()) * kByteTime_s, offset, kN, kind, bytes});
  };

  if (faults.stray_ff) {
    out.chunks.push_back({out.started_at_s - period / 2, std::string(1, '\xFF')});
    offset += 1;
  }
  const auto n = static_cast<std::size_t>(std::floor(run.duration_s * profile.rate_hz + 1e-9));
  std::optional<double> last_displayed;  // the last good value sent, which a frozen link repeats
  bool was_frozen = false;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * period;
    const double at = out.started_at_s + t;
    // Draw the signal for every line, sent or not, so a fault does not shift later values.
    double kN = force_at(run.truth, t, run.duration_s, rng);
    const double u_spike = rng.uniform(), u_size = rng.uniform(), u_sign = rng.uniform();
    if (u_spike < run.truth.spike_rate_hz * period)
      kN += (u_sign < 0.5 ? -1.0 : 1.0) * run.truth.spike_amplitude_kN * (0.5 + 0.5 * u_size);
    double displayed = std::round(kN / per_unit * scale) / scale;
    if (in_any(faults.silence, t, run.duration_s)) continue;
    if (last_displayed && in_any(faults.frozen, t, run.duration_s)) {
      emit(format->print(*last_displayed, profile.unit, profile.mode, profile.decimals), at, TruthLine::Kind::frozen,
           *last_displayed * per_unit);
      was_frozen = true;
      continue;
    }
    if (was_frozen && last_displayed && displayed == *last_displayed)
      displayed += 1.0 / scale;  // the first value after a freeze differs, so its end is visible
    was_frozen = false;
    const std::string line = format->print(displayed, profile.unit, profile.mode, profile.decimals);
    emit(line, at, TruthLine::Kind::valid, displayed * per_unit);
    last_displayed = displayed;
    if (faults.garbage_rate_hz > 0 && fault_rng.uniform() < faults.garbage_rate_hz * period)
      emit(corrupt(line, framing, fault_rng), at + period / 2, TruthLine::Kind::garbage, 0.0);
  }
  out.ended_at_s = out.lines.empty() ? out.started_at_s : out.lines.back().sent_at_s;
  return out;
}

}  // namespace draftlab::firmware
