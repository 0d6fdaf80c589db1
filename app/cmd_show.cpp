// draftlab show: one run as it was stored, right after it in the field: its figures, its
// events (dropouts, frozen values, garbage, the device gone, rejected lines) and its force
// trace, gross and net, as text on the terminal, or drawn (PNG, or an HTML page) with
// analysis/report through compare's force trace. Needs no model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "command.hpp"
#include "draftlab/compare/traces.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/report/html.hpp"
#include "draftlab/report/plot.hpp"
#include "draftlab/core/time.hpp"

namespace draftlab::app {

namespace {

// A stretch the stream-health policy flagged, or one line it refused, in seconds since the
// run's start.
struct Marked {
  std::string kind;  // dropout, frozen, garbage, device gone, rejected line
  double from_s = 0.0, to_s = 0.0;
  std::string detail;
};

// Each start event opens a stretch that its end event closes; one still open at the run's end
// lasts to its last reading.
std::vector<Marked> marked_events(const std::vector<store::EventRow>& events, double start_s, double last_s) {
  static const std::map<std::string, std::string> starts = {
      {"dropout", "dropout"}, {"frozen", "frozen"}, {"garbage_burst", "garbage"}, {"device_vanished", "device gone"}};
  static const std::map<std::string, std::string> ends = {
      {"dropout_end", "dropout"}, {"frozen_end", "frozen"}, {"garbage_end", "garbage"}, {"device_back", "device gone"}};
  std::vector<Marked> out;
  std::map<std::string, std::size_t> open;
  for (const auto& e : events) {
    const double at = e.at_s - start_s;
    if (auto s = starts.find(e.kind); s != starts.end()) {
      open[s->second] = out.size();
      out.push_back({s->second, at - e.duration_s, last_s, e.detail});
    } else if (auto x = ends.find(e.kind); x != ends.end()) {
      if (auto o = open.find(x->second); o != open.end()) {
        out[o->second].to_s = at;
        out[o->second].detail = e.detail;
        open.erase(o);
      }
    } else if (e.kind == "rejected") {
      out.push_back({"rejected line", at, at, e.reason + (e.detail.empty() ? "" : ": " + e.detail)});
    }
  }
  return out;
}

std::string number(std::optional<double> v, const char* format = "%.3f") {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

char mark_of(const std::string& kind) {
  if (kind == "dropout") return 'D';
  if (kind == "frozen") return 'F';
  if (kind == "garbage") return 'G';
  if (kind == "device gone") return 'X';
  return 'r';
}

// The trace as characters: each column the median of its share of the run; the row below
// marks the columns an event touches.
std::string text_trace(const compare::ForceTrace& t, const std::vector<Marked>& marks, int columns = 60,
                       int rows = 8) {
  if (t.kN.empty()) return "";
  const double t0 = t.time_s.front(), t1 = std::max(t.time_s.back(), t0 + 1e-9);
  std::vector<std::vector<double>> bins(static_cast<std::size_t>(columns));
  auto column_of = [&](double s) {
    return std::clamp(static_cast<int>((s - t0) / (t1 - t0) * columns), 0, columns - 1);
  };
  for (std::size_t i = 0; i < t.kN.size(); ++i) bins[static_cast<std::size_t>(column_of(t.time_s[i]))].push_back(t.kN[i]);
  std::vector<std::optional<double>> level(bins.size());
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t c = 0; c < bins.size(); ++c) {
    if (bins[c].empty()) continue;
    auto b = bins[c];
    std::nth_element(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(b.size() / 2), b.end());
    level[c] = b[b.size() / 2];
    lo = std::min(lo, *level[c]);
    hi = std::max(hi, *level[c]);
  }
  if (hi - lo < 1e-9) hi = lo + 1.0;
  std::vector<std::string> grid(static_cast<std::size_t>(rows), std::string(static_cast<std::size_t>(columns), ' '));
  for (std::size_t c = 0; c < level.size(); ++c) {
    if (!level[c]) continue;
    const int r = static_cast<int>(std::lround((*level[c] - lo) / (hi - lo) * (rows - 1)));
    grid[static_cast<std::size_t>(rows - 1 - r)][c] = '*';
  }
  std::string marks_row(static_cast<std::size_t>(columns), ' ');
  for (const auto& m : marks)
    for (int c = column_of(m.from_s); c <= column_of(m.to_s); ++c) marks_row[static_cast<std::size_t>(c)] = mark_of(m.kind);
  std::string out;
  char label[32];
  for (int r = 0; r < rows; ++r) {
    if (r == 0 || r == rows - 1)
      std::snprintf(label, sizeof label, "%8.3f |", r == 0 ? hi : lo);
    else
      std::snprintf(label, sizeof label, "%8s |", "");
    out += label + grid[static_cast<std::size_t>(r)] + "\n";
  }
  out += std::string(10, ' ') + marks_row + "\n";
  std::snprintf(label, sizeof label, "%.1f s", t0);
  std::string axis = std::string(10, ' ') + label;
  std::snprintf(label, sizeof label, "%.1f s", t1);
  axis += std::string(static_cast<std::size_t>(std::max(1, columns - static_cast<int>(axis.size()) + 10 -
                                                                  static_cast<int>(std::string(label).size()))),
                      ' ') +
          label;
  return out + axis + "\n";
}

report::Rgb colour_of(const std::string& kind) {
  if (kind == "dropout") return report::palette(4);   // vermillion
  if (kind == "frozen") return report::palette(1);    // sky blue
  if (kind == "garbage") return report::palette(6);   // yellow
  return report::palette(7);                          // black: the device gone
}

// compare's force trace (readings, median, rolling resistance), with the net trace beside the
// gross one and each flagged stretch shaded in its colour; rejected lines as crosses.
report::Figure figure_of(const compare::ForceTrace& t, const std::vector<Marked>& marks) {
  report::Figure f = compare::trace_figure(t);
  f.plot.series.front().label = "gross";
  double lo = *f.plot.y.min, hi = 1.0;
  for (double v : t.kN) hi = std::max(hi, v);
  if (t.rolling_kN && !t.kN.empty()) {
    std::vector<double> net;
    for (double v : t.kN) net.push_back(v - *t.rolling_kN);
    lo = std::min(lo, *std::min_element(net.begin(), net.end()));
    report::Series s = report::line_series("net (gross - rolling)", t.time_s, net, report::palette(0));
    s.line_width_px = 1.0;
    f.plot.series.push_back(std::move(s));
  }
  std::map<std::string, bool> labelled;
  report::Series rejected;
  rejected.label = "rejected line";
  rejected.colour = report::palette(7);
  rejected.marker = report::Marker::cross;
  for (const auto& m : marks) {
    if (m.kind == "rejected line") {
      rejected.x.push_back(m.from_s);
      rejected.y.push_back(lo);
      continue;
    }
    report::Band b;
    b.label = labelled[m.kind] ? "" : m.kind;
    labelled[m.kind] = true;
    // A stretch too short to see is widened to a tenth of a second.
    const double from = std::min(m.from_s, m.to_s - 0.05), to = std::max(m.to_s, m.from_s + 0.05);
    b.x = {from, to};
    b.low = {lo, lo};
    b.high = {hi, hi};
    b.colour = colour_of(m.kind);
    b.opacity = 0.3;
    f.plot.bands.push_back(b);
  }
  if (!rejected.x.empty()) f.plot.series.push_back(std::move(rejected));
  f.plot.y.min = lo;
  return f;
}

}  // namespace

int cmd_show(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"db", "the store", "DB"});
  p.addOption({"run", "the run to show (its number in 'draftlab runs')", "N"});
  p.addOption({"html", "write an HTML page of the run (figure, events) into DIR", "DIR"});
  p.addOption({"png", "write the run's force trace as a PNG image", "FILE"});
  p.addOption({"rolling-kN", "rolling resistance to subtract (default: the rolling run nearest in time)", "kN"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "One run as stored: readings, median, net and specific draft, the dropouts, frozen values, "
                     "garbage bursts and rejected lines, and its force trace, gross and net. Text on the terminal "
                     "by default; --png or --html draw it. Needs no model.",
                     status))
    return status;
  return guarded("show", [&] {
    bool ok = false;
    const long long wanted = required_value(p, "run").toLongLong(&ok);
    if (!ok || wanted < 1) throw InputError({"", std::nullopt, "--run"}, "must be a run number");
    runs::SummaryOptions options;
    options.include_excluded = true;  // asked for by number: shown, and said to be excluded
    if (p.isSet("rolling-kN")) {
      options.rolling_kN = number_value(p, "rolling-kN");
      if (!std::isfinite(*options.rolling_kN)) throw InputError({"", std::nullopt, "--rolling-kN"}, "must be finite");
    }
    const std::string db = to_std(required_value(p, "db"));
    auto store = store::Store::open_read_only(db);
    std::optional<runs::RunSummary> summary;
    for (auto& s : runs::summarise(store, options))
      if (s.run.id == wanted) summary = std::move(s);
    if (!summary) throw InputError({db, std::nullopt, "--run"}, "no run " + std::to_string(wanted) + " in the store");
    std::optional<compare::ForceTrace> trace;
    for (auto& t : compare::force_traces(store, options))
      if (t.run_id == wanted) trace = std::move(t);
    if (!trace) throw std::logic_error("run " + std::to_string(wanted) + " has a summary but no trace");
    const auto& run = summary->run;
    const double last_s = trace && !trace->time_s.empty() ? trace->time_s.back() : 0.0;
    const auto marks = marked_events(store.events(run.id), run.info.started_at_s, last_s);

    std::printf("%s\n", trace->title.c_str());
    std::printf("  started %s, %s s of readings; format %s, source %s\n", format_utc(run.info.started_at_s).c_str(),
                number(last_s, "%.1f").c_str(), run.info.format.c_str(), run.info.source.c_str());
    std::printf("  %zu readings stored, %zu used, %zu lines rejected; median %s kN, IQR %s kN\n", summary->stored,
                summary->count, summary->rejected, number(summary->median_kN).c_str(), number(summary->iqr_kN).c_str());
    if (run.info.kind == "run") {
      std::string rolling = number(summary->rolling_kN) + " kN";
      if (summary->rolling_run) rolling += " (run " + std::to_string(*summary->rolling_run) + ")";
      if (summary->specific_draft_kN_per_cm)
        std::printf("  rolling %s; net %s kN = %s kN/cm\n", rolling.c_str(), number(summary->net_draft_kN).c_str(),
                    number(summary->specific_draft_kN_per_cm, "%.4f").c_str());
      else
        std::printf("  no net draft: %s\n", summary->problem.c_str());
    }
    if (run.excluded) std::printf("  EXCLUDED: %s\n", run.excluded_reason.c_str());
    for (const auto& note : summary->notes) std::printf("  note: %s\n", note.c_str());
    std::printf("events (seconds since the run's start): %zu\n", marks.size());
    for (const auto& m : marks) {
      char when[48];
      if (m.to_s > m.from_s)
        std::snprintf(when, sizeof when, "%7.2f-%7.2f s", m.from_s, m.to_s);
      else
        std::snprintf(when, sizeof when, "%7.2f s        ", m.from_s);
      std::printf("  %s  %-13s %s\n", when, m.kind.c_str(), m.detail.c_str());
    }
    if (trace && !trace->kN.empty()) {
      std::printf("gross trace (kN; each column the median of its share of the run; below: D dropout, F frozen, "
                  "G garbage, X device gone, r rejected line)\n");
      std::fputs(text_trace(*trace, marks).c_str(), stdout);
    }

    if (p.isSet("png") || p.isSet("html")) {
      if (!trace || trace->kN.empty())
        throw InputError({db, std::nullopt, "--run"}, "run " + std::to_string(wanted) + " has no readings to draw");
      report::GuiSession gui;
      const report::Figure figure = figure_of(*trace, marks);
      if (p.isSet("png")) {
        const std::string path = to_std(p.value("png"));
        if (std::filesystem::is_directory(path)) throw InputError({path, std::nullopt, "--png"}, "is a directory");
        report::write_file(path, report::render_png(figure.plot, figure.size));
        std::printf("wrote %s\n", path.c_str());
      }
      if (p.isSet("html")) {
        report::Page page(trace->title);
        page.heading(trace->title, 1);
        page.paragraph(trace->summary);
        if (run.excluded) page.paragraph("Excluded: " + run.excluded_reason);
        page.figure(figure);
        report::Table table;
        table.caption = "Events, seconds since the run's start";
        table.header = {"from_s", "to_s", "kind", "detail"};
        table.numeric = {true, true, false, false};
        for (const auto& m : marks)
          table.rows.push_back({number(m.from_s, "%.2f"), number(m.to_s, "%.2f"), m.kind, m.detail});
        page.table(table);
        std::printf("wrote %s\n", page.write(to_std(p.value("html"))).string().c_str());
      }
    }
    return 0;
  });
}

}  // namespace draftlab::app
