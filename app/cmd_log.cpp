// draftlab log: live logging of one run, or of a run sheet run by run, from a serial port.
// Thin: options -> daq/serial (port, watchdog, Asio loop) + daq/msi + daq/store; prints the
// status line and each run's summary.
#include <unistd.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include <string>

#include "command.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/models/soil_file.hpp"
#include "draftlab/msi/format.hpp"
#include "draftlab/runs/robust.hpp"
#include "draftlab/serial/line_reader.hpp"
#include "draftlab/serial/logger.hpp"
#include "draftlab/serial/plan_walker.hpp"
#include "draftlab/serial/port.hpp"
#include "draftlab/serial/ports.hpp"
#include "draftlab/serial/store_ingest.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::app {

namespace {

using namespace std::chrono_literals;

InputError option_error(const std::string& option, const std::string& why) {
  return InputError({"", std::nullopt, "--" + option}, why);
}

// A predicted draft (kN) for a treatment, or nullopt when the source has none for it.
using Predictor = std::function<std::optional<double>(const Treatment&)>;

// --predicted FILE: any CSV with the treatment columns and predicted_kN_per_cm (the
// measured-dataset and `draftlab predict` layout). A row with the run's block wins over one
// without a block.
Predictor predictions_from_file(const std::string& path) {
  const csv::Table table = csv::read_file(path);
  const auto treatments = csv::read_treatments(table);
  const auto column = table.require_column("predicted_kN_per_cm");
  struct Row {
    Treatment t;
    double kN_per_cm;
  };
  std::vector<Row> rows;
  for (std::size_t r = 0; r < treatments.size(); ++r) rows.push_back({treatments[r], table.number(r, column)});
  return [rows](const Treatment& t) -> std::optional<double> {
    std::optional<double> any_block;
    for (const auto& row : rows) {
      if (treatment_key(row.t, true) != treatment_key(t, true)) continue;
      const double kN = row.kN_per_cm * t.width_cm;
      if (row.t.block == t.block) return kN;
      if (row.t.block == 0 && !any_block) any_block = kN;
    }
    return any_block;
  };
}

// --model NAME: an analytical model's prediction for the soil of --soil (default the
// thesis's site). A treatment the model cannot represent has no prediction, said so.
Predictor predictions_from_model(const std::string& name, const Soil& soil) {
  std::shared_ptr<const DraftModel> model = models::make_model(name);
  return [model, soil](const Treatment& t) -> std::optional<double> {
    try {
      return model->predict(t, soil).draft_kN;
    } catch (const InputError& e) {
      std::fprintf(stderr, "draftlab log: no %s prediction for %s: %s\n", model->name().c_str(),
                   describe(t).c_str(), e.what());
      return std::nullopt;
    }
  };
}

// The whole run's median so far (daq/runs), as the status line and summary show it.
std::optional<double> median_of(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return median(values);
}

std::string median_text(const std::vector<double>& values) {
  const auto m = median_of(values);
  if (!m) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", *m);
  return buf;
}

std::string difference_text(std::optional<double> measured_kN, std::optional<double> predicted_kN) {
  if (!measured_kN || !predicted_kN) return "";
  char buf[96];
  const double d = *measured_kN - *predicted_kN;
  std::snprintf(buf, sizeof buf, "predicted %.3f kN, difference %+.3f kN (%+.1f %%)", *predicted_kN, d,
                *predicted_kN != 0.0 ? 100.0 * d / *predicted_kN : 0.0);
  return buf;
}

struct RunTags {
  store::RunInfo info;
  std::optional<Treatment> treatment;  // for the prediction; none for a rolling run
};

RunTags tags_from_options(const QCommandLineParser& p) {
  RunTags tags;
  const std::string kind = to_std(p.value("kind"));
  if (kind != "run" && kind != "rolling") throw option_error("kind", "'" + kind + "' is not run or rolling");
  tags.info.kind = kind;
  const bool rolling = kind == "rolling";
  auto optional_number = [&](const char* name) -> std::optional<double> {
    if (!p.isSet(name)) {
      if (!rolling) throw option_error(name, "option is required for a run (or give --plan FILE)");
      return std::nullopt;
    }
    return number_value(p, name);
  };
  const auto block = optional_number("block");
  const auto speed = optional_number("speed-kph");
  const auto rake = optional_number("rake-deg");
  const auto depth = optional_number("depth-cm");
  const double width = number_value(p, "width-cm");
  if (block && (*block < 1 || *block != std::floor(*block)))
    throw option_error("block", "must be a positive whole block number");
  if (!rolling && *speed <= 0.0) throw option_error("speed-kph", "a run needs a travel speed above 0 km/h");
  Treatment t;
  t.block = block ? static_cast<int>(*block) : 0;
  t.speed_kph = speed.value_or(1.0);
  t.rake_deg = rake.value_or(45.0);
  t.depth_cm = depth.value_or(1.0);
  t.width_cm = width;
  t.replicate = static_cast<int>(number_value(p, "replicate"));
  try {
    validate(t);
  } catch (const InputError& e) {
    std::string field = e.where().field;
    std::replace(field.begin(), field.end(), '_', '-');
    const std::string message = e.what();
    throw option_error(field, message.substr(message.find(": ") + 2));
  }
  if (t.replicate < 1) throw option_error("replicate", "must be 1 or more");
  tags.info.block = block ? std::optional<int>(t.block) : std::nullopt;
  tags.info.speed_kph = speed;
  tags.info.rake_deg = rake;
  tags.info.depth_cm = depth;
  tags.info.width_cm = width;
  tags.info.replicate = t.replicate;
  tags.info.note = to_std(p.value("note"));
  if (!rolling) tags.treatment = t;
  return tags;
}

serial::LineSettings line_from_options(const QCommandLineParser& p) {
  serial::LineSettings line;
  line.baud = serial::checked_baud(number_value(p, "baud"));
  serial::apply_frame(line, to_std(p.value("frame")));
  line.flow = serial::parse_flow(to_std(p.value("flow")));
  return line;
}

serial::WatchdogConfig watchdog_from_options(const QCommandLineParser& p) {
  serial::WatchdogConfig w;
  if (p.isSet("interval-ms")) {
    const double ms = number_value(p, "interval-ms");
    if (ms < 1 || ms > 3'600'000) throw option_error("interval-ms", "must be between 1 ms and 1 h");
    w.line_interval = serial::Millis{static_cast<long>(ms)};
  }
  w.dropout_factor = number_value(p, "dropout-factor");
  if (w.dropout_factor < 1.5) throw option_error("dropout-factor", "must be at least 1.5 line intervals");
  const double frozen_s = number_value(p, "frozen-s");
  if (frozen_s <= 0) throw option_error("frozen-s", "must be above 0 s");
  w.frozen_after = serial::Millis{static_cast<long>(frozen_s * 1000.0)};
  const double lines = number_value(p, "garbage-lines");
  if (lines < 1 || lines != std::floor(lines)) throw option_error("garbage-lines", "must be a whole number >= 1");
  w.garbage_lines = static_cast<int>(lines);
  const double window_s = number_value(p, "garbage-window-s");
  if (window_s <= 0) throw option_error("garbage-window-s", "must be above 0 s");
  w.garbage_window = serial::Millis{static_cast<long>(window_s * 1000.0)};
  return w;
}

// A port problem at start is the user's to fix: exit 2.
serial::OpenPort open_or_input_error(const std::string& path, const serial::LineSettings& line) {
  try {
    return serial::open_port(path, line);
  } catch (const serial::PortError& e) {
    if (e.kind() == serial::PortError::Kind::other) throw;
    throw option_error("port", e.what());
  }
}

// --plan FILE: a run sheet as `draftlab plan` writes it (run_order,kind,block,speed_kph,
// rake_deg,depth_cm,width_cm; a rolling row leaves its treatment empty). Errors name the
// file, line and column.
std::vector<RunTags> read_plan(const std::string& path) {
  const csv::Table table = csv::read_file(path);
  const auto kind_col = table.column("kind");
  const auto order_col = table.column("run_order");
  const auto columns = csv::treatment_columns(table);
  std::vector<RunTags> plan;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    RunTags tags;
    tags.info.kind = kind_col ? table.cell(r, *kind_col) : "run";
    if (tags.info.kind != "run" && tags.info.kind != "rolling")
      throw InputError(table.where(r, *kind_col), "'" + tags.info.kind + "' is not run or rolling");
    tags.info.width_cm = columns.width_cm ? table.optional_number(r, *columns.width_cm).value_or(5.0) : 5.0;
    if (order_col) tags.info.extras.push_back({"run_order", table.cell(r, *order_col)});
    if (tags.info.kind == "rolling") {
      plan.push_back(tags);
      continue;
    }
    const Treatment t = csv::read_treatment(table, r, columns);
    if (t.speed_kph <= 0.0)
      throw InputError(table.where(r, columns.speed_kph), "a run needs a travel speed above 0 km/h");
    if (t.block > 0) tags.info.block = t.block;
    tags.info.speed_kph = t.speed_kph;
    tags.info.rake_deg = t.rake_deg;
    tags.info.depth_cm = t.depth_cm;
    tags.info.replicate = t.replicate;
    tags.treatment = t;
    plan.push_back(tags);
  }
  if (plan.empty()) throw InputError({path, std::nullopt, ""}, "the run sheet has no runs");
  return plan;
}

std::string label(const RunTags& tags) {
  if (!tags.treatment) return "rolling resistance (tine lifted)";
  return describe(*tags.treatment);
}

// Counts at a run's start, so its summary shows what happened during it.
struct RunMark {
  long dropouts = 0, frozen = 0, bursts = 0, vanishings = 0;
  static RunMark of(const serial::Watchdog& w) {
    return {w.dropouts(), w.frozen_events(), w.garbage_bursts(), w.vanishings()};
  }
};

const char* stop_text(const serial::Logger& logger) {
  switch (logger.stop_reason()) {
    case serial::StopReason::duration: return "duration reached";
    case serial::StopReason::signal: return logger.stop_signal() == SIGTERM ? "SIGTERM" : "SIGINT";
    case serial::StopReason::requested: return "stopped";
    case serial::StopReason::none: break;
  }
  return "port closed";
}

}  // namespace

int cmd_log(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"db", "the measurement store (created if absent)", "FILE"});
  p.addOption({"port", "serial port or pty; prefer the /dev/serial/by-id name ('draftlab ports')", "PATH"});
  p.addOption({"block", "block number of the run", "B"});
  p.addOption({"speed-kph", "travel speed, km/h", "S"});
  p.addOption({"rake-deg", "tine rake angle from the horizontal, degrees", "R"});
  p.addOption({"depth-cm", "working depth, cm", "D"});
  p.addOption({"width-cm", "tool width, cm (default 5, the thesis tine)", "W", "5"});
  p.addOption({"replicate", "replicate number (default 1)", "N", "1"});
  p.addOption({"kind", "run, or rolling for a dry pass with the tine lifted (default run)", "KIND", "run"});
  p.addOption({"note", "a note stored with the run", "TEXT"});
  p.addOption({"plan", "walk this run sheet ('draftlab plan'), commands on stdin: next, stop, skip, redo, "
                       "note TEXT, quit", "FILE"});
  p.addOption({"format", "line format: string1 (default), bare, sma, condec", "F", msi::kDefaultFormat});
  p.addOption({"baud", "baud rate (default 9600)", "BAUD", "9600"});
  p.addOption({"frame", "data bits, parity, stop bits (default 8N1)", "8N1", "8N1"});
  p.addOption({"flow", "host flow control: none (default), xonxoff, rtscts; the host never transmits", "F", "none"});
  p.addOption({"duration", "stop after this many seconds (default: until SIGINT/SIGTERM)", "S"});
  p.addOption({"interval-ms", "the instrument's line interval (default: learned from the stream)", "MS"});
  p.addOption({"dropout-factor", "silence longer than this many line intervals is a dropout (default 5)", "K", "5"});
  p.addOption({"frozen-s", "identical readings for longer than this are a frozen value (default 3)", "S", "3"});
  p.addOption({"garbage-lines", "this many rejected lines ... (default 3)", "K", "3"});
  p.addOption({"garbage-window-s", "... within this window are a garbage burst (default 1)", "S", "1"});
  p.addOption({"commit-ms", "commit interval, 10-250 ms (default 250): what a power cut can lose", "MS", "250"});
  p.addOption({"predicted", "predictions CSV (treatment columns + predicted_kN_per_cm) shown beside the run", "FILE"});
  p.addOption({"model", "analytical model whose prediction is shown beside the run (mckyes, godwin, asabe, ...)", "NAME"});
  p.addOption({"soil", "soil parameters for --model, key,value CSV (default the thesis's Table 5.1)", "FILE"});
  p.addOption({"status", "status line on stderr: auto (when a terminal, default), always, never", "WHEN", "auto"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Log a run live from an MSI 8000 on a serial port into the store, or walk a run sheet\n"
                     "run by run. Reads only; every reading, rejected line, dropout, frozen value, garbage\n"
                     "burst and reconnect is stored. Commits at most every --commit-ms; SIGINT or SIGTERM\n"
                     "end the run cleanly.",
                     status))
    return status;
  return guarded("log", [&] {
    const std::string db = to_std(required_value(p, "db"));
    const std::string port_path = to_std(required_value(p, "port"));
    const bool walking = p.isSet("plan");
    for (const char* tag : {"block", "speed-kph", "rake-deg", "depth-cm", "kind", "replicate", "note"})
      if (walking && p.isSet(tag)) throw option_error(tag, "give the run's tags or --plan, not both");
    const std::vector<RunTags> plan = walking ? read_plan(to_std(p.value("plan"))) : std::vector{tags_from_options(p)};
    const serial::LineSettings line = line_from_options(p);
    const std::string format_name = to_std(p.value("format"));
    std::unique_ptr<msi::LineFormat> format;
    try {
      format = msi::make_format(format_name);
    } catch (const std::invalid_argument& e) {
      throw option_error("format", e.what());
    }
    serial::LoggerOptions options;
    options.watchdog = watchdog_from_options(p);
    options.line = line;
    const double commit_ms = number_value(p, "commit-ms");
    if (commit_ms < 10 || commit_ms > 250) throw option_error("commit-ms", "must be between 10 and 250 ms");
    options.commit_interval = serial::Millis{static_cast<long>(commit_ms)};
    if (p.isSet("duration")) {
      const double s = number_value(p, "duration");
      if (!(s > 0)) throw option_error("duration", "must be above 0 s");
      options.duration = std::chrono::duration_cast<serial::SteadyClock::duration>(std::chrono::duration<double>(s));
    }
    const std::string when = to_std(p.value("status"));
    if (when != "auto" && when != "always" && when != "never")
      throw option_error("status", "'" + when + "' is not auto, always or never");
    const bool show_status = when == "always" || (when == "auto" && isatty(STDERR_FILENO));
    if (p.isSet("predicted") && p.isSet("model"))
      throw option_error("model", "give either --predicted or --model, not both");
    Predictor predict;
    if (p.isSet("predicted")) predict = predictions_from_file(to_std(p.value("predicted")));
    if (p.isSet("model"))
      predict = predictions_from_model(
          to_std(p.value("model")), p.isSet("soil") ? models::read_soil_file(to_std(p.value("soil"))) : Soil{});
    auto prediction_for = [&](const RunTags& tags) -> std::optional<double> {
      if (!predict || !tags.treatment) return std::nullopt;
      const auto kN = predict(*tags.treatment);
      if (!kN) std::fprintf(stderr, "draftlab log: no prediction for %s\n", describe(*tags.treatment).c_str());
      return kN;
    };

    // Everything the user gave is valid; a missing or busy port is still theirs to fix, and
    // is found before the store is touched.
    serial::OpenPort port = open_or_input_error(port_path, line);
    options.path = serial::reopen_path(port_path);

    store::Store store = store::Store::open(db);
    const store::Id session =
        store.begin_session("serial:" + port_path + " " + serial::describe(line),
                            walking ? "run sheet " + to_std(p.value("plan")) : plan.front().info.note,
                            serial::epoch_seconds(std::chrono::system_clock::now()));
    serial::StoreIngest ingest(store, session, std::move(format));

    boost::asio::io_context io;
    std::optional<serial::Logger> logger;
    // The run being logged: its place in the sheet, prediction and the counts at its start.
    std::optional<std::size_t> current;
    std::optional<double> predicted_kN;
    RunMark mark;
    std::optional<store::Id> last_run;
    int runs_logged = 0;

    auto begin = [&](std::size_t index) {
      store::RunInfo info = plan[index].info;
      info.started_at_s = serial::epoch_seconds(std::chrono::system_clock::now());
      info.format = format_name;
      info.source = options.path;
      last_run = ingest.begin_run(info);
      current = index;
      predicted_kN = prediction_for(plan[index]);
      mark = RunMark::of(logger->watchdog());
      ++runs_logged;
      if (walking)
        std::printf("run %lld: logging %zu/%zu %s\n", static_cast<long long>(*last_run), index + 1, plan.size(),
                    label(plan[index]).c_str());
      std::fflush(stdout);
    };
    auto end = [&](const std::string& outcome, const char* why) {
      if (!current || !ingest.in_run()) return;
      const store::Id run = *ingest.run();
      const auto now = std::chrono::system_clock::now();
      if (outcome != "done") store.append_event(run, serial::epoch_seconds(now), "operator", outcome, "run " + outcome + " by the operator");
      ingest.end_run(now);
      if (show_status) std::fputs("\n", stderr);
      const auto& w = logger->watchdog();
      const std::string diff = difference_text(median_of(ingest.run_kN()), predicted_kN);
      std::printf("run %lld (%s): %ld readings, median %s kN, %ld rejected, %ld dropouts, %ld frozen, %ld garbage "
                  "bursts, %ld reconnects%s%s\n",
                  static_cast<long long>(run), why, ingest.run_readings(), median_text(ingest.run_kN()).c_str(),
                  ingest.run_rejected(), w.dropouts() - mark.dropouts, w.frozen_events() - mark.frozen,
                  w.garbage_bursts() - mark.bursts, w.vanishings() - mark.vanishings, diff.empty() ? "" : "; ",
                  diff.c_str());
      std::fflush(stdout);
      current.reset();
    };
    auto prompt = [&](std::size_t upcoming) {
      if (upcoming < plan.size())
        std::printf("next: %zu/%zu %s ('next' starts it)\n", upcoming + 1, plan.size(), label(plan[upcoming]).c_str());
      std::fflush(stdout);
    };

    if (show_status) {
      options.on_status = [&] {
        const auto& w = logger->watchdog();
        const auto last = logger->last_value();
        char reading[32] = "-";
        if (last) std::snprintf(reading, sizeof reading, "%.3f", *last);
        const std::string diff = difference_text(median_of(ingest.run_kN()), predicted_kN);
        std::fprintf(stderr, "\r%s%s kN | median %s kN | n %ld | rejected %ld | dropouts %ld%s%s%s\x1b[K",
                     ingest.in_run() ? "" : "(between runs) ", reading, median_text(ingest.run_kN()).c_str(),
                     ingest.run_readings(), ingest.run_rejected(), w.dropouts() - mark.dropouts,
                     w.connected() ? "" : " | DEVICE GONE", diff.empty() ? "" : " | ", diff.c_str());
        std::fflush(stderr);
      };
    }
    serial::PlanWalker walker(plan.size());
    std::optional<serial::LineReader> commands;
    options.on_stop = [&] {
      if (commands) commands->stop();
    };
    logger.emplace(io, options, ingest, std::move(port));
    auto apply = [&](const std::vector<serial::PlanStep>& steps) {
      for (const auto& step : steps) {
        switch (step.kind) {
          case serial::PlanStep::Kind::start_run: begin(step.index); break;
          case serial::PlanStep::Kind::end_run: end(step.outcome, step.outcome.c_str()); break;
          case serial::PlanStep::Kind::note:
            if (last_run)
              store.append_event(*last_run, serial::epoch_seconds(std::chrono::system_clock::now()), "note", "",
                                 step.text);
            break;
          case serial::PlanStep::Kind::message: std::fprintf(stderr, "draftlab log: %s\n", step.text.c_str()); break;
          case serial::PlanStep::Kind::finish:
            if (commands) commands->stop();
            logger->stop(serial::StopReason::requested);
            break;
        }
      }
      if (!walker.finished() && !walker.logging()) prompt(walker.upcoming());
    };
    if (walking) {
      commands.emplace(
          io, STDIN_FILENO,
          [&](const std::string& text) { apply(walker.on_command(serial::parse_operator_command(text))); },
          [&] { apply(walker.on_end_of_input()); });
      prompt(0);
      commands->start();
    } else {
      begin(0);
    }
    logger->start();
    io.run();
    if (commands) commands->stop();
    end("done", stop_text(*logger));
    if (walking) std::printf("session %lld: %d runs logged\n", static_cast<long long>(session), runs_logged);
    return kExitOk;
  });
}

}  // namespace draftlab::app
