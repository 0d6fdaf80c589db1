#include "command.hpp"

#include <QTextStream>
#include <cstdio>
#include <exception>

#include "draftlab/core/error.hpp"

namespace draftlab::app {

std::string to_std(const QString& s) { return s.toStdString(); }

namespace {

// Qt's help names the program from a QCoreApplication object, which draftlab does not make
// ("<executable_name>" without one): name it and the command.
QString help_text(const QCommandLineParser& parser, const QString& command) {
  QString text = parser.helpText();
  text.replace("<executable_name>", "draftlab " + command);
  return text;
}

}  // namespace

bool parse_or_exit(QCommandLineParser& parser, const QStringList& args, const QString& description,
                   int& exit_status) {
  parser.setApplicationDescription(description);
  parser.addHelpOption();
  if (!parser.parse(args)) {
    std::fprintf(stderr, "draftlab %s: %s\n\n%s", qPrintable(args.value(0)), qPrintable(parser.errorText()),
                 qPrintable(help_text(parser, args.value(0))));
    exit_status = kExitBadInput;
    return false;
  }
  if (parser.isSet("help")) {
    std::fputs(qPrintable(help_text(parser, args.value(0))), stdout);
    exit_status = kExitOk;
    return false;
  }
  if (!parser.positionalArguments().isEmpty()) {
    std::fprintf(stderr, "draftlab %s: unexpected argument '%s'\n", qPrintable(args.value(0)),
                 qPrintable(parser.positionalArguments().first()));
    exit_status = kExitBadInput;
    return false;
  }
  return true;
}

int guarded(const char* command_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "draftlab %s: %s\n", command_name, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "draftlab %s: error: %s\n", command_name, e.what());
    return kExitFailure;
  }
}

QString required_value(const QCommandLineParser& parser, const QString& option) {
  if (!parser.isSet(option) && parser.value(option).isEmpty()) throw InputError({"", std::nullopt, "--" + to_std(option)}, "option is required");
  return parser.value(option);
}

double number_value(const QCommandLineParser& parser, const QString& option) {
  bool ok = false;
  double v = required_value(parser, option).toDouble(&ok);
  if (!ok)
    throw InputError({"", std::nullopt, "--" + to_std(option)},
                     "'" + to_std(parser.value(option)) + "' is not a number");
  return v;
}

}  // namespace draftlab::app
