#include <QCoreApplication>
#include <QStringList>
#include <QtGlobal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "command.hpp"
#include "draftlab/core/error.hpp"

namespace {

void print_usage(FILE* out) {
  std::fprintf(out,
               "Usage: draftlab COMMAND [OPTIONS]\n"
               "Measure and predict the draft force of tillage tools.\n\n"
               "Commands:\n");
  for (const auto& c : draftlab::app::commands()) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nOptions:\n  -h, --help     this text\n  -v, --version  the version and where the study's data are\n"
               "  --man          the manual page (roff)\n\n"
               "'draftlab help COMMAND' or 'draftlab COMMAND --help' describes a command.\n"
               "Exit status: 0 ok, 1 failure, 2 bad input.\n");
}

// Qt's own chatter (QStandardPaths on XDG_RUNTIME_DIR, font and platform notes) is about Qt,
// not about the user's data: it is dropped unless DRAFTLAB_QT_MESSAGES is set. A critical or
// fatal message is an internal failure and still shows.
void qt_messages(QtMsgType type, const QMessageLogContext&, const QString& message) {
  static const bool show = std::getenv("DRAFTLAB_QT_MESSAGES") != nullptr;
  if (!show && (type == QtDebugMsg || type == QtInfoMsg || type == QtWarningMsg)) return;
  std::fprintf(stderr, "draftlab: %s: %s\n", type == QtFatalMsg ? "fatal" : "internal", qPrintable(message));
}

// roff for man(7): a leading '.' or '\'' would be read as a request, '-' as a hyphen.
std::string roff(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '-' || c == '\\') out += '\\';
    out += c;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

// The manual page, from the same table as --help, so it never lists a command that is gone.
void print_man() {
  std::printf(".TH DRAFTLAB 1 \"\" \"draftlab %s\" \"User Commands\"\n", DRAFTLAB_VERSION);
  std::printf(".SH NAME\ndraftlab \\- measure and predict the draft force of tillage tools\n");
  std::printf(".SH SYNOPSIS\n.B draftlab\n.I COMMAND\n[\\fIOPTIONS\\fR]\n.br\n.B draftlab help\n.I COMMAND\n");
  std::printf(".SH DESCRIPTION\nLogs a tillage dynamometer in the field, replays recorded streams into a store, "
              "exports the measured dataset, predicts draft with analytical models and a DEM, compares and closes "
              "the loop. Each command's options: \\fBdraftlab help\\fR \\fICOMMAND\\fR.\n");
  std::printf(".SH COMMANDS\n");
  for (const auto& c : draftlab::app::commands())
    std::printf(".TP\n.B %s\n%s\n", roff(c.name).c_str(), roff(c.summary).c_str());
  std::printf(".SH EXIT STATUS\n.TP\n.B 0\nsuccess\n.TP\n.B 1\nan internal failure\n.TP\n.B 2\n"
              "bad input: the message names the file, line and field, or the option\n");
  std::printf(".SH ENVIRONMENT\n.TP\n.B DRAFTLAB_DATA_DIR\nthe folder of the study's data (the thesis tables), "
              "instead of PREFIX/share/draftlab/thesis\n.TP\n.B DRAFTLAB_QT_MESSAGES\nset: show Qt's own "
              "warnings (hidden otherwise)\n");
  std::printf(".SH FILES\n.TP\n.I PREFIX/share/draftlab/thesis\nthe thesis data: Appendix B, attained depths, "
              "Appendix C\n.TP\n.I FILE.meta.json\nthe provenance of each CSV draftlab writes, beside it\n");
}

int run_command(const char* name, const QStringList& args) {
  for (const auto& c : draftlab::app::commands())
    if (!std::strcmp(c.name, name)) return c.run(args);
  std::fprintf(stderr, "draftlab: unknown command '%s'\n\n", name);
  print_usage(stderr);
  return draftlab::kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  qInstallMessageHandler(qt_messages);
  QCoreApplication::setApplicationName("draftlab");
  QCoreApplication::setApplicationVersion(DRAFTLAB_VERSION);
  if (argc < 2) {
    print_usage(stderr);
    return draftlab::kExitBadInput;
  }
  const char* name = argv[1];
  if (!std::strcmp(name, "help") && argc > 2) return run_command(argv[2], {QString::fromLocal8Bit(argv[2]), "--help"});
  if (!std::strcmp(name, "--help") || !std::strcmp(name, "-h") || !std::strcmp(name, "help")) {
    print_usage(stdout);
    return draftlab::kExitOk;
  }
  if (!std::strcmp(name, "--version") || !std::strcmp(name, "-v")) {
    std::printf("draftlab %s\n", DRAFTLAB_VERSION);
    const auto data = draftlab::app::data_dir();
    std::printf("data: %s\n", data ? data->c_str() : "not found (set DRAFTLAB_DATA_DIR)");
    return draftlab::kExitOk;
  }
  if (!std::strcmp(name, "--man")) {
    print_man();
    return draftlab::kExitOk;
  }
  QStringList args;
  for (int i = 1; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);
  return run_command(name, args);
}
