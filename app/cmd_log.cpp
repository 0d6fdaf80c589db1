// draftlab log: live logging of one run, or of a run sheet run by run, from a serial port.
// Options and wiring only: the session (sheet, store, prediction, what the operator sees) is
// daq/serial's FieldSession; this file reads options, opens the port and the store, and puts
// the session's text on the terminal.
#include <unistd.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "cmd_log.hpp"
#include "command.hpp"
#include "model_catalogue.hpp"
#include "progress.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/msi/format.hpp"
#include "draftlab/serial/line_reader.hpp"
#include "draftlab/plan/sheet.hpp"
#include "draftlab/serial/field_session.hpp"
#include "draftlab/serial/logger.hpp"
#include "draftlab/serial/port.hpp"
#include "draftlab/serial/ports.hpp"
#include "draftlab/serial/store_ingest.hpp"
#include "draftlab/stats/prediction_table.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::app {

namespace {

using namespace std::chrono_literals;

InputError option_error(const std::string& option, const std::string& why) {
  return InputError({"", std::nullopt, "--" + option}, why);
}

using serial::Predictor;

// --predicted FILE: any CSV with the treatment columns and predicted_kN_per_cm (the
// measured-dataset and `draftlab predict` layout), joined by the one rule (stats/prediction_table.hpp).
Predictor predictions_from_file(const std::string& path) {
  auto table = std::make_shared<const stats::PredictionTable>(stats::read_prediction_table(path));
  return [table](const Treatment& t) -> std::optional<double> {
    const auto* p = table->find(t);
    if (!p) return std::nullopt;
    return p->predicted_kN_per_cm;
  };
}

// --model NAME: the catalogue's model (model_catalogue.hpp) for the soil of --soil. A treatment
// the model cannot represent has no prediction, said so. A simulation (the DEM) cannot run
// while the port streams, so every treatment of the sheet is predicted before logging starts,
// with its cost said first; a formula is evaluated as each run starts.
Predictor predictions_from_model(const SelectedModel& m, const std::vector<Treatment>& sheet) {
  auto one = [m](const Treatment& t) -> std::optional<double> {
    try {
      return units::specific_draft_kN_per_cm(m.model->predict(t, m.soil).draft_kN, t.width_cm);
    } catch (const InputError& e) {
      std::fprintf(stderr, "draftlab log: no %s prediction for %s: %s\n", m.name.c_str(), describe(t).c_str(),
                   e.what());
      return std::nullopt;
    }
  };
  if (!m.inputs.simulation) return one;
  if (!announce_cost(m, sheet, "log")) return nullptr;  // --estimate-cost
  std::map<std::string, std::optional<double>> known;
  for (const auto& t : distinct_treatments(sheet)) known[treatment_key(t, true)] = one(t);
  report_cache_use(m, "log");
  return [known](const Treatment& t) -> std::optional<double> {
    const auto it = known.find(treatment_key(t, true));
    return it == known.end() ? std::nullopt : it->second;
  };
}

serial::SessionRun tags_from_options(const QCommandLineParser& p) {
  serial::SessionRun tags;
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

// A port problem at start is the user's to fix: exit 2.
serial::OpenPort open_or_input_error(const std::string& path, const serial::LineSettings& line) {
  try {
    return serial::open_port(path, line);
  } catch (const serial::PortError& e) {
    if (e.kind() == serial::PortError::Kind::other) throw;
    throw option_error("port", e.what());
  }
}

const char* stop_text(const serial::Logger& logger) {
  switch (logger.stop_reason()) {
    case serial::StopReason::duration: return "duration reached";
    case serial::StopReason::signal:
      return logger.stop_signal() == SIGTERM ? "SIGTERM" : logger.stop_signal() == SIGHUP ? "SIGHUP" : "SIGINT";
    case serial::StopReason::requested: return "stopped";
    case serial::StopReason::failed: return "store failed";
    case serial::StopReason::none: break;
  }
  return "port closed";
}

}  // namespace

void add_health_options(QCommandLineParser& p) {
  p.addOption({"interval-ms", "the instrument's line interval (default: learned from the stream)", "MS"});
  p.addOption({"dropout-factor", "silence longer than this many line intervals is a dropout (default 5)", "K", "5"});
  p.addOption({"frozen-s", "identical readings for longer than this are flagged frozen (default 3; they stay "
                           "stored, 'runs --drop-frozen' leaves them out)", "S", "3"});
  p.addOption({"garbage-lines", "this many rejected lines ... (default 3)", "K", "3"});
  p.addOption({"garbage-window-s", "... within this window are a garbage burst (default 1)", "S", "1"});
}

serial::WatchdogConfig health_from_options(const QCommandLineParser& p) {
  serial::WatchdogConfig w;
  if (p.isSet("interval-ms")) {
    const double ms = number_value(p, "interval-ms");
    if (!(ms >= 1 && ms <= 3'600'000)) throw option_error("interval-ms", "must be between 1 ms and 1 h");
    w.line_interval = serial::Millis{static_cast<long>(ms)};
  }
  w.dropout_factor = number_value(p, "dropout-factor");
  if (!(w.dropout_factor >= 1.5 && w.dropout_factor <= 1000))
    throw option_error("dropout-factor", "must be between 1.5 and 1000 line intervals");
  const double frozen_s = number_value(p, "frozen-s");
  if (!(frozen_s > 0 && frozen_s <= 3600)) throw option_error("frozen-s", "must be above 0 s and at most 1 h");
  w.frozen_after = serial::Millis{static_cast<long>(frozen_s * 1000.0)};
  const double lines = number_value(p, "garbage-lines");
  if (!(lines >= 1 && lines <= 1e6) || lines != std::floor(lines)) throw option_error("garbage-lines", "must be a whole number >= 1");
  w.garbage_lines = static_cast<int>(lines);
  const double window_s = number_value(p, "garbage-window-s");
  if (!(window_s > 0 && window_s <= 3600))
    throw option_error("garbage-window-s", "must be above 0 s and at most 1 h");
  w.garbage_window = serial::Millis{static_cast<long>(window_s * 1000.0)};
  return w;
}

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
                       "note TEXT, quit; a sheet partly in the store resumes at its first run not logged", "FILE"});
  p.addOption({"format", QString::fromStdString("line format: " + msi::format_names_text()), "F", msi::kDefaultFormat});
  p.addOption({"baud", "baud rate (default 9600)", "BAUD", "9600"});
  p.addOption({"frame", "data bits, parity, stop bits (default 8N1)", "8N1", "8N1"});
  p.addOption({"flow", "host flow control: none (default), xonxoff, rtscts; the host never transmits", "F", "none"});
  p.addOption({"duration", "stop after this many seconds (default: until SIGINT/SIGTERM)", "S"});
  add_health_options(p);
  p.addOption({"commit-ms", "commit interval, 10-250 ms (default 250): what a power cut can lose", "MS", "250"});
  p.addOption({"disk-outage-s", "a full disk holds readings in memory this long before the run ends (default 300)",
               "S", "300"});
  p.addOption({"predicted", "predictions CSV (treatment columns + predicted_kN_per_cm) shown beside the run", "FILE"});
  add_model_options(p, "");  // the model whose prediction is shown beside the run
  p.addOption({"rolling-kN", "rolling resistance subtracted on the live screen (default: the rolling run nearest "
                             "in time, as 'runs' takes it)", "kN"});
  p.addOption({"status", "status line on stderr: auto (when a terminal, default), always, never", "WHEN", "auto"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Log a run live from an MSI 8000 on a serial port into the store, or walk a run sheet\n"
                     "run by run. Reads only; every reading, rejected line, dropout, frozen value, garbage\n"
                     "burst and reconnect is stored. Commits at most every --commit-ms; SIGINT, SIGTERM or\n"
                     "SIGHUP end the run cleanly. Exit 1 when the store was lost (deleted, moved, or its disk\n"
                     "full past --disk-outage-s): stderr names the rescue copy holding everything logged.",
                     status))
    return status;
  return guarded("log", [&] {
    const std::string db = to_std(required_value(p, "db"));
    const std::string port_path = to_std(required_value(p, "port"));
    const bool walking = p.isSet("plan");
    for (const char* tag : {"block", "speed-kph", "rake-deg", "depth-cm", "kind", "replicate", "note"})
      if (walking && p.isSet(tag)) throw option_error(tag, "give the run's tags or --plan, not both");
    std::vector<serial::SessionRun> plan;
    if (walking)
      for (const auto& planned : plan::read_sheet(to_std(p.value("plan")))) plan.push_back(serial::session_run(planned));
    else
      plan.push_back(tags_from_options(p));
    const serial::LineSettings line = line_from_options(p);
    const std::string format_name = to_std(p.value("format"));
    std::unique_ptr<msi::LineFormat> format;
    try {
      format = msi::make_format(format_name);
    } catch (const std::invalid_argument& e) {
      throw option_error("format", e.what());
    }
    serial::LoggerOptions options;
    options.watchdog = health_from_options(p);
    options.line = line;
    const double commit_ms = number_value(p, "commit-ms");
    if (commit_ms < 10 || commit_ms > 250) throw option_error("commit-ms", "must be between 10 and 250 ms");
    options.commit_interval = serial::Millis{static_cast<long>(commit_ms)};
    const double outage_s = number_value(p, "disk-outage-s");
    if (!(outage_s > 0 && outage_s <= 86400)) throw option_error("disk-outage-s", "must be between 0 and 86400 s");
    if (p.isSet("duration")) {
      const double s = number_value(p, "duration");
      if (!(s > 0)) throw option_error("duration", "must be above 0 s");
      options.duration = std::chrono::duration_cast<serial::SteadyClock::duration>(std::chrono::duration<double>(s));
    }
    const std::string when = to_std(p.value("status"));
    if (when != "auto" && when != "always" && when != "never")
      throw option_error("status", "'" + when + "' is not auto, always or never");
    const ProgressLine status_lines(when == "never" ? nullptr : stderr,
                                    when == "always" ? ProgressLine::When::always : ProgressLine::When::terminal);
    const bool show_status = status_lines.drawing();
    if (p.isSet("predicted") && p.isSet("model"))
      throw option_error("model", "give either --predicted or --model, not both");
    Predictor predict;
    if (p.isSet("predicted")) predict = predictions_from_file(to_std(p.value("predicted")));
    if (p.isSet("model")) {
      std::vector<Treatment> sheet;
      for (const auto& run : plan)
        if (run.treatment) sheet.push_back(*run.treatment);
      predict = predictions_from_model(select_model(p, to_std(p.value("model")), "log"), sheet);
      if (!predict) return kExitOk;
    }
    std::optional<double> rolling_kN;
    if (p.isSet("rolling-kN")) {
      rolling_kN = number_value(p, "rolling-kN");
      if (!std::isfinite(*rolling_kN) || *rolling_kN < 0)
        throw option_error("rolling-kN", "must be a finite force of 0 kN or more");
    }

    // Everything the user gave is valid; a missing or busy port is still theirs to fix, and
    // is found before the store is touched.
    serial::OpenPort port = open_or_input_error(port_path, line);
    options.path = serial::reopen_path(port_path);

    store::Store store = store::Store::open(db);
    serial::FieldSessionConfig config;
    config.runs = std::move(plan);
    config.walking = walking;
    config.session_source = "serial:" + port_path + " " + serial::describe(line);
    config.session_note = walking ? "run sheet " + to_std(p.value("plan")) : config.runs.front().info.note;
    config.format_name = format_name;
    config.run_source = options.path;
    config.predict = std::move(predict);
    config.rolling_kN = rolling_kN;
    config.disk_outage_s = outage_s;
    if (options.duration) config.duration_s = std::chrono::duration<double>(*options.duration).count();

    // The status takes two lines of stderr, redrawn in place; anything else printed clears it first.
    bool status_drawn = false;
    auto clear_status = [&] {
      if (!status_drawn) return;
      status_lines.clear_two();
      status_drawn = false;
    };
    serial::FieldOutput output;
    output.say = [&](const std::string& text) {
      clear_status();
      std::printf("%s\n", text.c_str());
      std::fflush(stdout);
    };
    output.warn = [&](const std::string& text) {
      clear_status();
      std::fprintf(stderr, "draftlab log: %s\n", text.c_str());
    };
    serial::FieldSession session(store, std::move(config), std::move(format), output,
                                 std::chrono::system_clock::now());
    // A closed terminal's reader gone must not kill the logger mid-run: writes fail instead.
    std::signal(SIGPIPE, SIG_IGN);

    boost::asio::io_context io;
    std::optional<serial::Logger> logger;
    std::optional<serial::LineReader> commands;
    if (show_status) {
      options.on_status = [&] {
        const auto lines = session.status(std::chrono::system_clock::now());
        status_lines.show_two(lines.first, lines.second);
        status_drawn = true;
      };
    }
    options.on_stop = [&] {
      if (commands) commands->stop();
    };
    session.on_finish = [&] {
      if (commands) commands->stop();
      logger->stop(serial::StopReason::requested);
    };
    logger.emplace(io, options, session, std::move(port));
    if (walking)
      commands.emplace(
          io, STDIN_FILENO,
          [&](const std::string& text) { session.command(text, std::chrono::system_clock::now()); },
          [&] { session.end_of_input(std::chrono::system_clock::now()); });
    session.start(std::chrono::system_clock::now());
    if (commands) commands->start();
    logger->start();
    io.run();
    if (commands) commands->stop();
    session.close(stop_text(*logger), std::chrono::system_clock::now());
    clear_status();
    if (walking)
      std::printf("session %lld: %d runs logged\n", static_cast<long long>(session.session()), session.runs_logged());
    if (const auto trouble = session.settle()) {
      std::fflush(stdout);
      std::fprintf(stderr, "draftlab log: %s\n", trouble->c_str());
      return kExitFailure;
    }
    return kExitOk;
  });
}

}  // namespace draftlab::app
