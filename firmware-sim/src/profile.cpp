#include "draftlab/firmware/profile.hpp"

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/msi/format.hpp"

namespace draftlab::firmware {

double Profile::run_start_s(std::size_t run) const {
  double t = start_s;
  for (std::size_t i = 0; i <= run; ++i) {
    if (runs[i].started_at_s) t = *runs[i].started_at_s;
    if (i < run) t += runs[i].duration_s + gap_s;
  }
  return t;
}

std::vector<std::string> Profile::extra_columns() const {
  std::vector<std::string> names;
  for (const auto& r : runs)
    for (const auto& [name, value] : r.extra)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

namespace {

// A JSON object whose every key must be read: an unknown key is a typo, and an error.
class Fields {
 public:
  Fields(const QJsonValue& v, std::string path, const std::string& file) : path_(std::move(path)), file_(file) {
    if (!v.isObject()) fail(path_, "must be an object");
    obj_ = v.toObject();
  }

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw InputError({file_, std::nullopt, field}, why);
  }
  std::string at(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  bool has(const char* key) {
    seen_.insert(key);
    return obj_.contains(key) && !obj_.value(key).isNull();
  }
  QJsonValue raw(const char* key) {
    seen_.insert(key);
    return obj_.value(key);
  }
  double number(const char* key, double fallback, double min = -INFINITY, double max = INFINITY) {
    if (!has(key)) return fallback;
    auto v = obj_.value(key);
    if (!v.isDouble()) fail(at(key), "must be a number");
    const double d = v.toDouble();
    if (!std::isfinite(d) || d < min || d > max)
      fail(at(key), "must lie in [" + num(min) + ", " + num(max) + "]");
    return d;
  }
  std::optional<double> optional_number(const char* key, double min, double max) {
    if (!has(key)) return std::nullopt;
    return number(key, 0.0, min, max);
  }
  std::string text(const char* key, const std::string& fallback) {
    if (!has(key)) return fallback;
    auto v = obj_.value(key);
    if (!v.isString()) fail(at(key), "must be a string");
    return v.toString().toStdString();
  }
  bool flag(const char* key, bool fallback) {
    if (!has(key)) return fallback;
    auto v = obj_.value(key);
    if (!v.isBool()) fail(at(key), "must be true or false");
    return v.toBool();
  }
  double utc(const char* key, double fallback) {
    if (!has(key)) return fallback;
    auto t = parse_utc(text(key, ""));
    if (!t) fail(at(key), "must be an ISO 8601 UTC time such as 2026-03-01T08:00:00Z");
    return *t;
  }
  void done() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it)
      if (!seen_.count(it.key().toStdString())) fail(at(it.key().toStdString().c_str()), "unknown field");
  }
  const QJsonObject& object() const { return obj_; }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  QJsonObject obj_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

std::vector<Window> windows(Fields& f, const char* key, const std::string& file) {
  std::vector<Window> out;
  if (!f.has(key)) return out;
  auto v = f.raw(key);
  if (!v.isArray()) f.fail(f.at(key), "must be a list of {\"at_s\": .., \"duration_s\": ..}");
  auto a = v.toArray();
  for (qsizetype i = 0; i < a.size(); ++i) {
    Fields w(a[i], f.at(key) + "[" + std::to_string(i) + "]", file);
    Window win{w.number("at_s", 0.0, 0.0), w.number("duration_s", 0.0, 0.0)};
    w.done();
    out.push_back(win);
  }
  return out;
}

Faults faults_of(const QJsonValue& v, const std::string& path, const std::string& file, Faults base) {
  Fields f(v, path, file);
  if (f.has("silence")) base.silence = windows(f, "silence", file);
  if (f.has("frozen")) base.frozen = windows(f, "frozen", file);
  base.garbage_rate_hz = f.number("garbage_rate_hz", base.garbage_rate_hz, 0.0, 1000.0);
  base.stray_ff = f.flag("stray_ff", base.stray_ff);
  base.split_writes = f.flag("split_writes", base.split_writes);
  f.done();
  return base;
}

Truth truth_of(const QJsonValue& v, const std::string& path, const std::string& file) {
  Fields f(v, path, file);
  Truth t;
  if (!f.has("steady_kN")) f.fail(f.at("steady_kN"), "is required: the steady gross force of the run");
  t.steady_kN = f.number("steady_kN", 0.0, -1e4, 1e4);
  t.noise_sd_kN = f.number("noise_sd_kN", 0.0, 0.0, 1e3);
  t.spike_rate_hz = f.number("spike_rate_hz", 0.0, 0.0, 1e3);
  t.spike_amplitude_kN = f.number("spike_amplitude_kN", 0.0, 0.0, 1e4);
  t.start_transient_s = f.number("start_transient_s", 0.0, 0.0, 1e4);
  t.stop_transient_s = f.number("stop_transient_s", 0.0, 0.0, 1e4);
  t.transient_from_kN = f.number("transient_from_kN", 0.0, -1e4, 1e4);
  f.done();
  return t;
}

std::string scalar_text(const QJsonValue& v) {
  if (v.isString()) return v.toString().toStdString();
  if (v.isBool()) return v.toBool() ? "true" : "false";
  std::ostringstream s;
  s.precision(15);
  s << v.toDouble();
  return s.str();
}

RunProfile run_of(const QJsonValue& v, const std::string& path, const std::string& file) {
  Fields f(v, path, file);
  RunProfile r;
  r.kind = f.text("kind", "run");
  if (r.kind != "run" && r.kind != "rolling") f.fail(f.at("kind"), "must be \"run\" or \"rolling\"");
  if (f.has("block")) {
    const double b = f.number("block", 0, 0, 1e6);
    if (b != std::floor(b)) f.fail(f.at("block"), "must be a whole number");
    r.block = static_cast<int>(b);
  }
  r.speed_kph = f.optional_number("speed_kph", 0.0, 40.0);
  r.rake_deg = f.optional_number("rake_deg", 0.0, 90.0);
  r.depth_cm = f.optional_number("depth_cm", 0.0, 100.0);
  if (r.kind == "run") {
    for (const char* k : {"block", "speed_kph", "rake_deg", "depth_cm"})
      if (!f.has(k)) f.fail(f.at(k), "is required for a run (only rolling runs have no treatment)");
    if (*r.depth_cm <= 0) f.fail(f.at("depth_cm"), "must be positive");
    if (*r.rake_deg <= 0) f.fail(f.at("rake_deg"), "must be positive");
  }
  r.width_cm = f.number("width_cm", 5.0, 1e-3, 300.0);
  r.replicate = static_cast<int>(f.number("replicate", 1, 1, 1e6));
  r.note = f.text("note", "");
  if (f.has("started_at_utc")) r.started_at_s = f.utc("started_at_utc", 0.0);
  r.duration_s = f.number("duration_s", 30.0, 0.0, 86400.0);
  if (!f.has("truth")) f.fail(f.at("truth"), "is required");
  r.truth = truth_of(f.raw("truth"), f.at("truth"), file);
  if (f.has("extra")) {
    auto e = f.raw("extra");
    if (!e.isObject()) f.fail(f.at("extra"), "must be an object of name: value");
    auto o = e.toObject();
    for (auto it = o.begin(); it != o.end(); ++it) {
      const auto name = it.key().toStdString();
      static const std::set<std::string> reserved = {"file", "kind", "block", "speed_kph", "rake_deg", "depth_cm",
                                                     "width_cm", "started_at_utc", "format", "unit", "replicate", "note"};
      if (reserved.count(name) || name.empty() || name.find_first_of(",\"\n# ") != std::string::npos)
        f.fail(f.at("extra") + "." + name, "is not a usable extra column name");
      if (!it.value().isString() && !it.value().isDouble() && !it.value().isBool())
        f.fail(f.at("extra") + "." + name, "must be a number, a string or a boolean");
      r.extra.emplace_back(name, scalar_text(it.value()));
    }
  }
  // "faults" is read by the caller, which knows the profile's defaults.
  f.has("faults");
  f.done();
  return r;
}

long line_of_offset(const std::string& text, int offset) {
  long line = 1;
  for (int i = 0; i < offset && i < static_cast<int>(text.size()); ++i) line += text[static_cast<std::size_t>(i)] == '\n';
  return line;
}

}  // namespace

Profile parse_profile(const std::string& json, const std::string& file_name) {
  QJsonParseError error{};
  auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &error);
  if (error.error != QJsonParseError::NoError)
    throw InputError({file_name, line_of_offset(json, error.offset), ""},
                     "not valid JSON: " + error.errorString().toStdString());
  Profile p;
  p.file = file_name;
  Fields f(doc.object(), "", file_name);
  if (!doc.isObject()) f.fail("", "the profile must be a JSON object");
  p.rate_hz = f.number("rate_hz", 10.0, 1e-3, 1000.0);
  p.format = f.text("format", msi::kDefaultFormat);
  try {
    msi::make_format(p.format);
  } catch (const std::invalid_argument& e) {
    f.fail("format", e.what());
  }
  auto unit = msi::unit_from_code(f.text("unit", "kN"));
  if (!unit) f.fail("unit", "must be one of lb, kg, t, kN, N");
  p.unit = *unit;
  auto mode = msi::mode_from_string(f.text("mode", "gross"));
  if (!mode) f.fail("mode", "must be \"gross\" or \"net\"");
  p.mode = *mode;
  p.decimals = static_cast<int>(f.number("decimals", 2, 0, 4));
  p.seed = static_cast<std::uint64_t>(f.number("seed", 1, 0, 9007199254740992.0));
  p.start_s = f.utc("start_utc", p.start_s);
  p.gap_s = f.number("gap_s", 60.0, 0.0, 1e6);
  if (f.has("faults")) p.faults = faults_of(f.raw("faults"), "faults", file_name, {});
  if (!f.has("runs") || !f.raw("runs").isArray() || f.raw("runs").toArray().isEmpty())
    f.fail("runs", "must be a non-empty list of runs");
  auto runs = f.raw("runs").toArray();
  for (qsizetype i = 0; i < runs.size(); ++i) {
    const std::string path = "runs[" + std::to_string(i) + "]";
    p.runs.push_back(run_of(runs[i], path, file_name));
    auto faults = runs[i].toObject().value("faults");
    if (!faults.isUndefined() && !faults.isNull()) p.runs.back().faults = faults_of(faults, path + ".faults", file_name, p.faults);
  }
  f.done();
  return p;
}

Profile load_profile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, std::nullopt, "--profile"}, "cannot open the profile");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_profile(ss.str(), path);
}

Faults faults_from_names(const std::string& names, Faults base) {
  std::stringstream in(names);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name == "silence")
      base.silence.push_back({-0.40, 3.0});  // negative at_s: a fraction of the run's duration
    else if (name == "frozen")
      base.frozen.push_back({-0.65, 3.0});
    else if (name == "garbage")
      base.garbage_rate_hz = 0.5;
    else if (name == "stray-ff")
      base.stray_ff = true;
    else if (name == "split")
      base.split_writes = true;
    else if (!name.empty())
      throw InputError({"", std::nullopt, "--faults"},
                       "unknown fault '" + name + "' (silence, frozen, garbage, stray-ff, split)");
  }
  return base;
}

}  // namespace draftlab::firmware
