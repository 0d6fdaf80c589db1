#include "draftlab/replay/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/msi/format.hpp"

namespace draftlab::replay {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kRequired = {"file", "kind", "block", "speed_kph", "rake_deg", "depth_cm"};
const std::vector<std::string> kOptional = {"width_cm", "started_at_utc", "replicate", "format", "unit",
                                            "note",     "attained_depth_cm", "run_order"};

std::string read_all(const std::string& path, const InputLocation& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, "cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r"));
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

// "# extra-columns: a,b" lines, and the line of the header (the first other non-blank line).
void scan_comments(const std::string& text, std::vector<std::string>& extras, long& header_line) {
  std::istringstream in(text);
  std::string line;
  long n = 0;
  header_line = 0;
  const std::string key = "extra-columns:";
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] != '#') {
      if (!header_line) header_line = n;
      continue;
    }
    const std::string body = trim(t.substr(1));
    if (body.rfind(key, 0) == 0)
      for (auto& name : csv::split_record(body.substr(key.size())))
        if (!name.empty()) extras.push_back(name);
  }
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool listed(const std::vector<std::string>& names, const std::string& name) {
  return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return lower(n) == lower(name); });
}

std::string sidecar_for(const fs::path& capture) {
  for (const fs::path& p : {fs::path(capture).replace_extension(".times.csv"), fs::path(capture.string() + ".times.csv")})
    if (fs::exists(p)) return p.string();
  return "";
}

void check_sidecar(const std::string& path, std::uintmax_t capture_size) {
  auto t = csv::read_file(path);
  const auto off = t.require_column("offset");
  const auto at = t.require_column("received_at_utc");
  long last_offset = -1;
  double last_at = -1e300;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const long o = t.integer(r, off);
    if (r == 0 && o != 0) throw InputError(t.where(r, off), "the first chunk must start at offset 0");
    if (o <= last_offset) throw InputError(t.where(r, off), "offsets must increase");
    if (static_cast<std::uintmax_t>(o) >= capture_size && capture_size > 0)
      throw InputError(t.where(r, off), "offset lies beyond the capture's " + std::to_string(capture_size) + " bytes");
    auto when = parse_utc(t.cell(r, at));
    if (!when) throw InputError(t.where(r, at), utc_refusal(t.cell(r, at)));
    if (*when < last_at) throw InputError(t.where(r, at), "arrival times must not go back");
    last_offset = o;
    last_at = *when;
  }
  if (t.rows.empty() && capture_size > 0) throw InputError({path, std::nullopt, "offset"}, "no chunks listed");
}

}  // namespace

Manifest read_manifest(const std::string& path, const std::string& default_format, bool allow_outside) {
  Manifest m;
  m.path = path;
  m.text = read_all(path, {path, std::nullopt, "--manifest"});
  long header_line = 0;
  scan_comments(m.text, m.extra_columns, header_line);
  const auto table = csv::parse(m.text, path);
  for (const auto& name : kRequired) table.require_column(name);
  std::set<std::string> seen;
  for (const auto& col : table.header) {
    const bool known = listed(kRequired, col) || listed(kOptional, col) || listed(m.extra_columns, col);
    if (!known)
      throw InputError({path, header_line, col},
                       "unknown column (a typo? to carry it into the export, declare it: '# extra-columns: " + col + "')");
    if (!seen.insert(lower(col)).second) throw InputError({path, header_line, col}, "column appears twice");
  }
  for (const auto& e : m.extra_columns)
    if (!table.column(e)) throw InputError({path, header_line, e}, "declared in '# extra-columns' but not in the header");

  const fs::path base = fs::path(path).parent_path();
  auto col = [&](const char* name) { return table.column(name); };
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    ManifestRow row;
    row.line = table.row_lines[r];
    auto text = [&](const char* name) -> std::string {
      auto c = col(name);
      return c ? table.cell(r, *c) : std::string();
    };
    auto where = [&](const char* name) { return InputLocation{path, row.line, name}; };

    row.file = text("file");
    if (row.file.empty()) throw InputError(where("file"), "no capture file named");
    const fs::path capture = fs::path(row.file).is_absolute() ? fs::path(row.file) : base / row.file;
    if (!fs::is_regular_file(capture))
      throw InputError(where("file"), "capture '" + row.file + "' not found (looked for " + capture.string() + ")");
    if (!allow_outside) {
      std::error_code ec_base, ec_capture;
      const fs::path real_base = fs::weakly_canonical(fs::absolute(base.empty() ? fs::path(".") : base), ec_base);
      const fs::path real = fs::weakly_canonical(fs::absolute(capture), ec_capture);
      const fs::path rel = real.lexically_relative(real_base);
      if (ec_base || ec_capture || rel.empty() || *rel.begin() == "..")
        throw InputError(where("file"), "capture '" + row.file + "' lies outside the manifest's folder " +
                                            real_base.string() + " (it is " + real.string() +
                                            "): move it there, or give --allow-outside");
    }
    row.capture_path = capture.string();
    row.sidecar_path = sidecar_for(capture);

    auto& info = row.info;
    info.kind = text("kind");
    if (info.kind != "run" && info.kind != "rolling")
      throw InputError(where("kind"), "'" + info.kind + "' is neither run nor rolling");
    info.source = row.file;
    if (info.kind == "rolling") {
      for (const char* f : {"block", "speed_kph", "rake_deg", "depth_cm"})
        if (!csv::Table::is_missing(text(f)))
          throw InputError(where(f), "a rolling run (tine lifted) has no treatment: leave it empty");
    } else {
      Treatment t;
      t.block = static_cast<int>(table.integer(r, *col("block")));
      t.speed_kph = table.number(r, *col("speed_kph"));
      t.rake_deg = table.number(r, *col("rake_deg"));
      t.depth_cm = table.number(r, *col("depth_cm"));
      if (auto w = col("width_cm"); w && !table.missing(r, *w)) t.width_cm = table.number(r, *w);
      if (auto a = col("attained_depth_cm"); a && !table.missing(r, *a)) t.attained_depth_cm = table.number(r, *a);
      validate(t, path, row.line);
      info.block = t.block;
      info.speed_kph = t.speed_kph;
      info.rake_deg = t.rake_deg;
      info.depth_cm = t.depth_cm;
      info.width_cm = t.width_cm;
    }
    if (info.kind == "rolling")
      if (auto w = col("width_cm"); w && !table.missing(r, *w)) {
        info.width_cm = table.number(r, *w);
        if (!(info.width_cm > 0)) throw InputError(where("width_cm"), "must be positive");
      }
    if (auto c = col("replicate"); c && !table.missing(r, *c)) {
      const long rep = table.integer(r, *c);
      if (rep < 1) throw InputError(where("replicate"), "must be 1 or more");
      info.replicate = static_cast<int>(rep);
    }
    if (auto c = col("run_order"); c && !table.missing(r, *c)) table.integer(r, *c);  // validated, carried as text
    info.note = text("note");
    row.format = text("format").empty() ? default_format : text("format");
    try {
      msi::make_format(row.format);
    } catch (const std::invalid_argument& e) {
      throw InputError(where("format"), e.what());
    }
    info.format = row.format;
    if (!text("unit").empty()) {
      auto u = msi::unit_from_code(text("unit"));
      if (!u) throw InputError(where("unit"), "'" + text("unit") + "' is not one of lb, kg, t, kN, N");
      row.unit = *u;
    }
    if (!text("started_at_utc").empty()) {
      auto t = parse_utc(text("started_at_utc"));
      if (!t) throw InputError(where("started_at_utc"), utc_refusal(text("started_at_utc")));
      info.started_at_s = *t;
      row.has_start_time = true;
    }
    if (!row.sidecar_path.empty()) {
      check_sidecar(row.sidecar_path, fs::file_size(capture));
      if (!row.has_start_time) {
        auto side = csv::read_file(row.sidecar_path);
        if (!side.rows.empty()) {
          info.started_at_s = *parse_utc(side.cell(0, side.require_column("received_at_utc")));
          row.has_start_time = true;
        }
      }
    }
    if (!row.has_start_time)
      throw InputError(where("started_at_utc"), "no start time, and no sidecar " +
                                                    fs::path(capture).replace_extension(".times.csv").string() +
                                                    " with arrival times");
    // Carried to the measured dataset, in the manifest's column order.
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      const auto& name = table.header[c];
      if (lower(name) == "attained_depth_cm" || lower(name) == "run_order" || listed(m.extra_columns, name))
        info.extras.emplace_back(lower(name) == "attained_depth_cm" || lower(name) == "run_order" ? lower(name) : name,
                                 table.cell(r, c));
    }
    m.rows.push_back(std::move(row));
  }
  if (m.rows.empty()) throw InputError({path, std::nullopt, ""}, "the manifest lists no capture");
  return m;
}

std::vector<TimedBytes> load_capture(const ManifestRow& row, double nominal_rate_hz) {
  const std::string bytes = read_all(row.capture_path, {row.capture_path, std::nullopt, "file"});
  std::vector<TimedBytes> out;
  if (!row.sidecar_path.empty()) {
    auto t = csv::read_file(row.sidecar_path);
    const auto off = t.require_column("offset");
    const auto at = t.require_column("received_at_utc");
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const auto from = static_cast<std::size_t>(t.integer(r, off));
      const auto to = r + 1 < t.rows.size() ? static_cast<std::size_t>(t.integer(r + 1, off)) : bytes.size();
      out.push_back({*parse_utc(t.cell(r, at)), bytes.substr(from, to - from)});
    }
    return out;
  }
  // No arrival times: one chunk per line at the nominal rate.
  const auto end = msi::make_format(row.format)->framing().end;
  std::size_t from = 0;
  std::size_t k = 0;
  while (from < bytes.size()) {
    std::size_t to = bytes.find(static_cast<char>(end), from);
    to = to == std::string::npos ? bytes.size() : to + 1;
    out.push_back({row.info.started_at_s + static_cast<double>(k++) / nominal_rate_hz, bytes.substr(from, to - from)});
    from = to;
  }
  return out;
}

}  // namespace draftlab::replay
