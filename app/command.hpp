#pragma once
// The draftlab command line is a table of subcommands; each lives in its own cmd_*.cpp
// and stays thin: parse options, call the libraries, print.
#include <QCommandLineParser>
#include <QStringList>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace draftlab::app {

struct Command {
  const char* name;
  const char* summary;
  // args: the subcommand name followed by its arguments. Returns the exit status.
  int (*run)(const QStringList& args);
};

const std::vector<Command>& commands();

// Sets up --help and the description, parses args. On a parse error prints it with the
// subcommand's usage and returns false with exit_status 2; on --help prints and returns
// false with exit_status 0.
bool parse_or_exit(QCommandLineParser& parser, const QStringList& args, const QString& description,
                   int& exit_status);

// Runs body, mapping InputError to exit 2 and other exceptions to exit 1, printing the
// message on stderr as "draftlab NAME: ...".
int guarded(const char* command_name, const std::function<int()>& body);

// A required option's value; throws InputError naming the option when it is absent.
QString required_value(const QCommandLineParser& parser, const QString& option);
// The one parser of numeric options: the value as a finite number (nan, inf and 1e999 refused)
// in [min, max]; InputError naming the option otherwise (exit 2).
double number_value(const QCommandLineParser& parser, const QString& option,
                    double min = -std::numeric_limits<double>::max(),
                    double max = std::numeric_limits<double>::max());
// The same for a whole number.
long integer_value(const QCommandLineParser& parser, const QString& option, long min, long max);

std::string to_std(const QString& s);

}  // namespace draftlab::app
