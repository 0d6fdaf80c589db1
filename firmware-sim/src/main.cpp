// msi-sim: the MSI 7300/8000 emulator. Writes a capture directory (bytes, arrival times,
// truth, replay manifest) from a profile.
#include <QCommandLineParser>
#include <QCoreApplication>
#include <csignal>
#include <cstdio>

#include "draftlab/core/error.hpp"
#include "draftlab/firmware/capture.hpp"
#include "draftlab/firmware/profile.hpp"
#include "draftlab/firmware/pty.hpp"
#include "draftlab/msi/format.hpp"

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName("msi-sim");
  QCommandLineParser p;
  p.setApplicationDescription(
      "Emulates an MSI 7300 Dynalink 2 / MSI 8000 display: writes, for each run of the profile, the bytes the "
      "serial port would deliver (NAME.cap), their arrival times (NAME.times.csv) and the truth of every line "
      "(NAME.truth.csv), plus manifest.csv for 'draftlab replay' and truth.csv.");
  p.addHelpOption();
  p.addOption({"out", "capture directory to write (created if absent)", "DIR"});
  // --pty: the live logger's test device (firmware-sim/src/pty.cpp).
  p.addOption({"pty", "stream in real time on a pseudo-terminal instead, printing 'pty PATH'"});
  p.addOption({"link", "with --pty: keep this symlink pointing at the current pty (a by-id stand-in)", "PATH"});
  p.addOption({"truth", "with --pty: write every line as sent (seq,run,line,sent_at_utc,sent_at_s,kind,kN)", "FILE"});
  p.addOption({"baud", "with --pty: the line's baud rate (default 9600)", "BAUD", "9600"});
  p.addOption({"vanish-at", "with --pty: the device vanishes this many seconds after streaming starts", "S"});
  p.addOption({"vanish-for", "with --pty: and comes back, under a new pty name, after this long (default 1)", "S", "1"});
  p.addOption({"linger", "with --pty: keep the pty open this long after the last run (default 0)", "S", "0"});
  p.addOption({"loop", "with --pty: stream the runs again and again until killed"});
  p.addOption({"profile", "the simulation profile (JSON)", "FILE"});
  p.addOption({"format", QString::fromStdString("line format, overriding the profile's: " + draftlab::msi::format_names_text()), "F"});
  p.addOption({"faults", "faults added to every run: silence,frozen,garbage,stray-ff,split", "LIST"});
  p.addOption({"seed", "random seed, overriding the profile's", "N"});
  if (!p.parse(app.arguments())) {
    std::fprintf(stderr, "msi-sim: %s\n\n%s", qPrintable(p.errorText()), qPrintable(p.helpText()));
    return draftlab::kExitBadInput;
  }
  if (p.isSet("help")) {
    std::fputs(qPrintable(p.helpText()), stdout);
    return draftlab::kExitOk;
  }
  try {
    if (!p.isSet("profile")) throw draftlab::InputError({"", std::nullopt, "--profile"}, "option is required");
    if (!p.isSet("out") && !p.isSet("pty"))
      throw draftlab::InputError({"", std::nullopt, "--out"}, "option is required (or --pty)");
    auto profile = draftlab::firmware::load_profile(p.value("profile").toStdString());
    if (p.isSet("format")) {
      profile.format = p.value("format").toStdString();
      try {
        draftlab::msi::make_format(profile.format);
      } catch (const std::invalid_argument& e) {
        throw draftlab::InputError({"", std::nullopt, "--format"}, e.what());
      }
    }
    if (p.isSet("seed")) {
      bool ok = false;
      profile.seed = p.value("seed").toULongLong(&ok);
      if (!ok) throw draftlab::InputError({"", std::nullopt, "--seed"}, "must be a whole number");
    }
    if (p.isSet("faults")) {
      const auto names = p.value("faults").toStdString();
      profile.faults = draftlab::firmware::faults_from_names(names, profile.faults);
      for (auto& run : profile.runs)
        if (run.faults) run.faults = draftlab::firmware::faults_from_names(names, *run.faults);
    }
    if (p.isSet("pty")) {
      auto seconds = [&](const char* name) {
        bool ok = false;
        const double v = p.value(name).toDouble(&ok);
        if (!ok || v < 0) throw draftlab::InputError({"", std::nullopt, std::string("--") + name}, "must be seconds >= 0");
        return v;
      };
      draftlab::firmware::PtyOptions options;
      bool ok = false;
      options.baud = p.value("baud").toInt(&ok);
      if (!ok) throw draftlab::InputError({"", std::nullopt, "--baud"}, "must be a whole number");
      options.link = p.value("link").toStdString();
      options.truth_path = p.value("truth").toStdString();
      if (p.isSet("vanish-at")) options.vanish_at_s = seconds("vanish-at");
      options.vanish_for_s = seconds("vanish-for");
      options.linger_s = seconds("linger");
      options.loop = p.isSet("loop");
      if (const int signo = draftlab::firmware::serve_pty(profile, options, stdout)) {
        // Ended by a signal, its link removed: die of it, as the caller expects of one.
        std::signal(signo, SIG_DFL);
        std::raise(signo);
      }
      return draftlab::kExitOk;
    }
    const auto manifest = draftlab::firmware::write_capture(profile, p.value("out").toStdString());
    std::printf("%zu runs written; manifest %s\n", profile.runs.size(), manifest.c_str());
    return draftlab::kExitOk;
  } catch (const draftlab::InputError& e) {
    std::fprintf(stderr, "msi-sim: %s\n", e.what());
    return draftlab::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msi-sim: error: %s\n", e.what());
    return draftlab::kExitFailure;
  }
}
