#pragma once
// The draftlab command line is a table of subcommands; each lives in its own cmd_*.cpp
// and stays thin: parse options, call the libraries, print.
#include <QCommandLineParser>
#include <QStringList>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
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
// The same for a subcommand whose first argument names what it runs (`soiltest shear`,
// `calibrate repose`): that name is taken out before the options are parsed (parse_or_exit
// refuses positional arguments); empty when the first argument is an option or absent.
bool parse_named_or_exit(QCommandLineParser& parser, const QStringList& args, const QString& description,
                         QString& name, int& exit_status);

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

// The study's data (the thesis tables). Looked for, in order: $DRAFTLAB_DATA_DIR; the install
// layout beside the executable, PREFIX/bin/draftlab -> PREFIX/share/draftlab/thesis (the build
// tree mirrors it: build/app -> build/share/draftlab/thesis); data/thesis in the executable's
// folder (a copied bundle). No source path is compiled in.
std::vector<std::string> data_dir_candidates();
std::optional<std::string> data_dir();
// NAME in data_dir(); InputError naming where it looked when the data are not found.
std::string data_file(const std::string& name, const std::string& option);


// The provenance of a CSV draftlab writes goes beside it, in FILE.meta.json, so the CSV itself
// starts with its header and opens in R, pandas, Excel and SPSS with their defaults.
// fields: key and JSON value text, in order; "draftlab_version" comes first.
// Values are written with core's JSON writer (draftlab/core/json.hpp: json_string, json_number);
// indent: the spaces before each field (2 at the top level).
using JsonFields = std::vector<std::pair<std::string, std::string>>;
std::string json_object(const JsonFields& fields, int indent = 2);
void write_meta(const std::string& csv_path, const std::string& command, const JsonFields& fields);

}  // namespace draftlab::app
