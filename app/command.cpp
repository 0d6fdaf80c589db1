#include "command.hpp"

#include <QTextStream>
#include <cstdio>
#include <exception>

#include "draftlab/core/csv.hpp"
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

namespace {

std::string range_text(double min, double max) {
  char buf[128];
  if (min == -std::numeric_limits<double>::max())
    std::snprintf(buf, sizeof buf, "must be at most %g", max);
  else if (max == std::numeric_limits<double>::max())
    std::snprintf(buf, sizeof buf, "must be at least %g", min);
  else
    std::snprintf(buf, sizeof buf, "must be between %g and %g", min, max);
  return buf;
}

}  // namespace

double number_value(const QCommandLineParser& parser, const QString& option, double min, double max) {
  const std::string text = to_std(required_value(parser, option).trimmed());
  const InputLocation where{"", std::nullopt, "--" + to_std(option)};
  const auto v = csv::parse_finite(text);
  if (!v) throw InputError(where, "'" + text + "' is not a finite number");
  if (*v < min || *v > max) throw InputError(where, "'" + text + "' " + range_text(min, max));
  return *v;
}

long integer_value(const QCommandLineParser& parser, const QString& option, long min, long max) {
  const std::string text = to_std(required_value(parser, option).trimmed());
  const InputLocation where{"", std::nullopt, "--" + to_std(option)};
  const auto v = csv::parse_integer(text);
  if (!v) throw InputError(where, "'" + text + "' is not a whole number");
  if (*v < min || *v > max)
    throw InputError(where, "'" + text + "' " + range_text(static_cast<double>(min), static_cast<double>(max)));
  return *v;
}

}  // namespace draftlab::app
