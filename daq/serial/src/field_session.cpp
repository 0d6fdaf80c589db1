#include "draftlab/serial/field_session.hpp"

#include <cmath>
#include <cstdio>

namespace draftlab::serial {

namespace {

std::string fit(std::string line) {
  if (line.size() > kStatusColumns) line.resize(kStatusColumns);
  return line;
}

// mm:ss, or h:mm:ss from an hour on.
std::string clock_text(double seconds) {
  const long s = std::max(0L, std::lround(seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", s / 60, s % 60);
  return buf;
}

// The treatment in few columns: "b2 3km/h rake45 d25cm".
std::string short_label(const SessionRun& run) {
  if (!run.treatment) return "rolling (tine lifted)";
  const Treatment& t = *run.treatment;
  char buf[96];
  if (t.block > 0)
    std::snprintf(buf, sizeof buf, "b%d %gkm/h rake%g d%gcm", t.block, t.speed_kph, t.rake_deg, t.depth_cm);
  else
    std::snprintf(buf, sizeof buf, "%gkm/h rake%g d%gcm", t.speed_kph, t.rake_deg, t.depth_cm);
  std::string s = buf;
  if (t.width_cm != 5.0) {
    std::snprintf(buf, sizeof buf, " w%gcm", t.width_cm);
    s += buf;
  }
  return s;
}

std::string number(std::optional<double> v, const char* format = "%.3f") {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

bool same_value(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || std::fabs(*a - *b) < 1e-9);
}

std::optional<std::string> extra(const store::RunInfo& info, const std::string& name) {
  for (const auto& [k, v] : info.extras)
    if (k == name) return v;
  return std::nullopt;
}

}  // namespace

SessionRun session_run(const plan::PlannedRun& planned) {
  SessionRun run;
  run.info.kind = planned.kind;
  run.info.width_cm = planned.width_cm;
  if (planned.run_order) run.info.extras.push_back({"run_order", *planned.run_order});
  if (planned.treatment) {
    const Treatment& t = *planned.treatment;
    if (t.block > 0) run.info.block = t.block;
    run.info.speed_kph = t.speed_kph;
    run.info.rake_deg = t.rake_deg;
    run.info.depth_cm = t.depth_cm;
    run.info.replicate = t.replicate;
    run.treatment = t;
  }
  return run;
}

std::string label(const SessionRun& run) {
  if (!run.treatment) return "rolling resistance (tine lifted)";
  return describe(*run.treatment);
}

FieldSession::FieldSession(store::Store& store, FieldSessionConfig config, std::unique_ptr<msi::LineFormat> format,
                           FieldOutput output, SystemTime now)
    : store_(store),
      config_(std::move(config)),
      out_(std::move(output)),
      session_(store_.begin_session(config_.session_source, config_.session_note, epoch_seconds(now))),
      ingest_(store_, session_, std::move(format)),
      walker_(config_.runs.size(), config_.walking ? logged_flags(already_logged()) : std::vector<bool>{}),
      session_started_(now) {
  if (config_.disk_outage_s) ingest_.set_disk_outage_limit(std::chrono::duration<double>(*config_.disk_outage_s));
  if (!config_.walking) return;
  // A resumed sheet: the last stored run is the one on screen, for `redo` and `note`.
  const auto stored = already_logged();
  for (std::size_t i = 0; i < stored.size(); ++i) {
    if (!stored[i]) continue;
    run_of_[i] = *stored[i];
    if (!last_run_ || *stored[i] > *last_run_) {
      last_run_ = *stored[i];
      walker_.set_last(i);
    }
  }
}

std::vector<bool> FieldSession::logged_flags(const std::vector<std::optional<store::Id>>& runs) {
  std::vector<bool> flags;
  for (const auto& r : runs) flags.push_back(r.has_value());
  return flags;
}

// A planned run is already logged when an ended, included run of the store has its kind,
// treatment, width and run_order; each stored run accounts for one planned run.
std::vector<std::optional<store::Id>> FieldSession::already_logged() const {
  std::vector<std::optional<store::Id>> logged(config_.runs.size());
  std::vector<store::RunRecord> stored;
  for (auto& r : store_.runs())
    if (r.ended_at_s && !r.excluded) stored.push_back(std::move(r));
  std::vector<bool> used(stored.size(), false);
  for (std::size_t i = 0; i < config_.runs.size(); ++i) {
    const store::RunInfo& want = config_.runs[i].info;
    for (std::size_t j = 0; j < stored.size() && !logged[i]; ++j) {
      const store::RunInfo& got = stored[j].info;
      if (used[j] || got.kind != want.kind || got.block != want.block || !same_value(got.speed_kph, want.speed_kph) ||
          !same_value(got.rake_deg, want.rake_deg) || !same_value(got.depth_cm, want.depth_cm) ||
          std::fabs(got.width_cm - want.width_cm) > 1e-9 || extra(got, "run_order") != extra(want, "run_order"))
        continue;
      used[j] = true;
      logged[i] = stored[j].id;
    }
  }
  return logged;
}

void FieldSession::start(SystemTime now) {
  if (!config_.walking) {
    begin(0, now);
    return;
  }
  std::size_t logged = 0;
  const auto done = already_logged();
  for (const auto& r : done) logged += r.has_value();
  if (logged > 0) {
    char buf[200];
    if (walker_.upcoming() >= config_.runs.size())
      std::snprintf(buf, sizeof buf, "resuming the run sheet: all %zu planned runs are already in the store",
                    config_.runs.size());
    else
      std::snprintf(buf, sizeof buf, "resuming the run sheet: %zu of %zu planned runs are already in the store; "
                    "starting at %zu/%zu", logged, config_.runs.size(), walker_.upcoming() + 1, config_.runs.size());
    out_.say(buf);
  }
  prompt();
}

void FieldSession::prompt() {
  if (walker_.finished() || walker_.logging()) return;
  const std::size_t upcoming = walker_.upcoming();
  char buf[256];
  if (upcoming < config_.runs.size())
    std::snprintf(buf, sizeof buf, "next: %zu/%zu %s ('next' starts it)", upcoming + 1, config_.runs.size(),
                  label(config_.runs[upcoming]).c_str());
  else
    std::snprintf(buf, sizeof buf, "the run sheet is done ('quit' ends the session)");
  out_.say(buf);
}

void FieldSession::begin(std::size_t index, SystemTime now) {
  const SessionRun& planned = config_.runs[index];
  store::RunInfo info = planned.info;
  info.started_at_s = epoch_seconds(now);
  info.format = config_.format_name;
  info.source = config_.run_source;
  // The rolling resistance is found before this run exists, so a rolling run is never its own.
  rolling_ = {};
  if (planned.treatment) {
    runs::SummaryOptions options;
    options.rolling_kN = config_.rolling_kN;
    rolling_ = runs::rolling_for(store_, options, info.started_at_s);
  }
  const store::Id run = ingest_.begin_run(info);
  current_ = index;
  run_of_[index] = run;
  last_run_ = run;
  run_started_ = now;
  all_gross_ = true;
  dropouts_ = frozen_ = bursts_ = vanishings_ = 0;
  predicted_kN_per_cm_.reset();
  if (config_.predict && planned.treatment) {
    predicted_kN_per_cm_ = config_.predict(*planned.treatment);
    if (!predicted_kN_per_cm_) out_.warn("no prediction for " + describe(*planned.treatment));
  }
  ++runs_logged_;
  if (config_.walking) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "run %lld: logging %zu/%zu %s", static_cast<long long>(run), index + 1,
                  config_.runs.size(), label(planned).c_str());
    out_.say(buf);
  }
}

FieldSession::Live FieldSession::live() const {
  Live l;
  runs::SummaryOptions options;
  options.rolling_kN = config_.rolling_kN;
  const auto level = runs::level_of(ingest_.run_kN(), options, rolling_.kN.value_or(0.0));
  l.median_kN = level.median_kN;
  if (current_ && config_.runs[*current_].treatment) {
    l.net = runs::net_draft(level.median_kN, rolling_.kN, config_.rolling_kN.has_value(), all_gross_,
                            config_.runs[*current_].info.width_cm);
    l.predicted_kN_per_cm = predicted_kN_per_cm_;
  }
  return l;
}

void FieldSession::end(const std::string& outcome, const std::string& why, SystemTime now) {
  if (!current_ || !ingest_.in_run()) return;
  const store::Id run = *ingest_.run();
  if (outcome != "done")
    store_.append_event(run, epoch_seconds(now), "operator", outcome, "run " + outcome + " by the operator");
  const Live l = live();
  ingest_.end_run(now);
  std::string line;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "run %lld (%s): %ld readings, median %s kN, %ld rejected, %ld dropouts, %ld frozen, %ld garbage "
                "bursts, %ld reconnects",
                static_cast<long long>(run), why.c_str(), ingest_.run_readings(), number(l.median_kN).c_str(),
                ingest_.run_rejected(), dropouts_, frozen_, bursts_, vanishings_);
  line = buf;
  if (config_.runs[*current_].treatment) {
    if (l.net.specific_draft_kN_per_cm) {
      std::snprintf(buf, sizeof buf, "; net %.3f kN = %.3f kN/cm", *l.net.net_draft_kN, *l.net.specific_draft_kN_per_cm);
      line += buf;
      if (l.predicted_kN_per_cm) {
        const double d = *l.net.specific_draft_kN_per_cm - *l.predicted_kN_per_cm;
        std::snprintf(buf, sizeof buf, ", predicted %.3f kN/cm, difference %+.3f kN/cm (%+.1f %%)",
                      *l.predicted_kN_per_cm, d, *l.predicted_kN_per_cm != 0.0 ? 100.0 * d / *l.predicted_kN_per_cm : 0.0);
        line += buf;
      }
    } else if (!l.net.problem.empty()) {
      line += "; no net draft: " + l.net.problem;
    }
  }
  out_.say(line);
  current_.reset();
}

void FieldSession::apply(const std::vector<plan::PlanStep>& steps, SystemTime now) {
  using K = plan::PlanStep::Kind;
  for (const auto& step : steps) {
    switch (step.kind) {
      case K::start_run: begin(step.index, now); break;
      case K::end_run: end(step.outcome, step.outcome, now); break;
      case K::exclude:
        if (auto it = run_of_.find(step.index); it != run_of_.end()) {
          store_.set_excluded(it->second, true, step.outcome, epoch_seconds(now));
          out_.say("run " + std::to_string(it->second) + " excluded: " + step.outcome);
        }
        break;
      case K::note:
        if (auto it = run_of_.find(step.index); it != run_of_.end()) {
          store_.append_event(it->second, epoch_seconds(now), "note", "", step.text);
          store_.commit();
          out_.say("note stored on run " + std::to_string(it->second) + " (" + std::to_string(step.index + 1) + "/" +
                   std::to_string(config_.runs.size()) + "): " + step.text);
        }
        break;
      case K::message: out_.warn(step.text); break;
      case K::finish:
        if (on_finish) on_finish();
        break;
    }
  }
  prompt();
}

void FieldSession::command(std::string_view line, SystemTime now) {
  apply(walker_.on_command(plan::parse_operator_command(line)), now);
}

void FieldSession::end_of_input(SystemTime now) { apply(walker_.on_end_of_input(), now); }

void FieldSession::close(const std::string& why, SystemTime now) { end("done", why, now); }

StatusLines FieldSession::status(SystemTime now) const {
  StatusLines s;
  const double session_s = std::chrono::duration<double>(now - session_started_).count();
  std::string countdown;
  if (config_.duration_s) countdown = " | stops in " + clock_text(*config_.duration_s - session_s);
  // The device's and the disk's state matter more than the counts: kept when the line is cut.
  std::string gone = connected_ ? "" : " | DEVICE GONE";
  if (const std::string disk = ingest_.warning(); !disk.empty()) gone += " | " + disk;
  if (current_ && ingest_.in_run()) {
    const SessionRun& planned = config_.runs[*current_];
    std::string where = "run " + std::to_string(*ingest_.run());
    if (config_.walking) where += " " + std::to_string(*current_ + 1) + "/" + std::to_string(config_.runs.size());
    const double run_s = std::chrono::duration<double>(now - run_started_).count();
    s.first = fit(where + " " + short_label(planned) + " | " + clock_text(run_s) + countdown);
    const Live l = live();
    std::string figures = number(last_value_) + " kN | n " + std::to_string(ingest_.run_readings()) + " | med " +
                          number(l.median_kN);
    if (planned.treatment) {
      figures += " | net " + number(l.net.specific_draft_kN_per_cm) + " kN/cm";
      if (l.predicted_kN_per_cm) {
        figures += " pred " + number(l.predicted_kN_per_cm);
        if (l.net.specific_draft_kN_per_cm && *l.predicted_kN_per_cm != 0.0)
          figures += " " + number(100.0 * (*l.net.specific_draft_kN_per_cm - *l.predicted_kN_per_cm) /
                                      *l.predicted_kN_per_cm,
                                  "%+.0f%%");
      }
    }
    if (dropouts_ || frozen_ || bursts_)
      figures += " | drop " + std::to_string(dropouts_) + " froz " + std::to_string(frozen_) + " garb " +
                 std::to_string(bursts_);
    if (ingest_.run_rejected()) figures += " | rej " + std::to_string(ingest_.run_rejected());
    if (!gone.empty() && figures.size() + gone.size() > kStatusColumns)
      figures.resize(kStatusColumns - gone.size());
    s.second = fit(figures + gone);
    return s;
  }
  std::string next;
  const std::size_t upcoming = walker_.upcoming();
  if (config_.walking && upcoming < config_.runs.size())
    next = " | next " + std::to_string(upcoming + 1) + "/" + std::to_string(config_.runs.size()) + " " +
           short_label(config_.runs[upcoming]);
  s.first = fit("between runs" + next + " | " + clock_text(session_s) + countdown);
  std::string figures = "live " + number(last_value_) + " kN, not stored";
  if (last_run_) figures += " | run " + std::to_string(*last_run_) + " ended";
  if (config_.walking && upcoming < config_.runs.size()) figures += " | 'next' starts";
  if (!gone.empty() && figures.size() + gone.size() > kStatusColumns) figures.resize(kStatusColumns - gone.size());
  s.second = fit(figures + gone);
  return s;
}

std::vector<LineOutcome> FieldSession::feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) {
  auto outcomes = ingest_.feed(data, size, received_at);
  for (const auto& o : outcomes) {
    if (o.rejected) continue;
    last_value_ = o.value;
    if (ingest_.in_run() && o.mode != "gross") all_gross_ = false;
  }
  return outcomes;
}

void FieldSession::reopened(SystemTime at) { ingest_.reopened(at); }

void FieldSession::record(const WatchdogEvent& event, SystemTime at, SystemTime since) {
  if (event.kind == EventKind::device_vanished) connected_ = false;
  if (event.kind == EventKind::device_back) connected_ = true;
  if (!ingest_.in_run()) {
    // Nothing is stored between runs, but the operator should know the link is bad before `next`.
    out_.warn(std::string("between runs: ") + event_name(event.kind) + ": " + event.detail);
    return;
  }
  {
    switch (event.kind) {
      case EventKind::dropout: ++dropouts_; break;
      case EventKind::frozen: ++frozen_; break;
      case EventKind::garbage_burst: ++bursts_; break;
      case EventKind::device_vanished: ++vanishings_; break;
      default: break;
    }
  }
  ingest_.record(event, at, since);
}

void FieldSession::commit() { ingest_.commit(); }

}  // namespace draftlab::serial
