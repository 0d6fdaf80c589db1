#include "command.hpp"

#include "draftlab/core/json.hpp"

#include <QTextStream>
#include <cmath>
#include <cstdio>
#include <exception>
#include <cstdlib>
#include <filesystem>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"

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
  // Our own -h/--help: Qt's addHelpOption() also adds --help-all, which lists Qt's own options.
  parser.addOption({{"h", "help"}, "this help"});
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

bool parse_named_or_exit(QCommandLineParser& parser, const QStringList& args, const QString& description,
                         QString& name, int& exit_status) {
  QStringList rest = args;
  name = rest.size() > 1 && !rest[1].startsWith('-') ? rest.takeAt(1) : QString();
  return parse_or_exit(parser, rest, description, exit_status);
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

namespace draftlab::app {

std::string json_object(const JsonFields& fields, int indent) {
  JsonWriter w(indent / 2 - 1);
  w.begin_object();
  for (const auto& [name, value] : fields) w.key(name).raw(value);
  w.end_object();
  return w.str();
}

void write_meta(const std::string& csv_path, const std::string& command, const JsonFields& fields) {
  JsonFields all = {{"draftlab_version", json_string(DRAFTLAB_VERSION)},
                    {"command", json_string(command)},
                    {"csv", json_string(std::filesystem::path(csv_path).filename().string())}};
  all.insert(all.end(), fields.begin(), fields.end());
  write_file_replacing(csv_path + ".meta.json", json_object(all) + "\n");
}

}  // namespace draftlab::app

namespace draftlab::app {

std::vector<std::string> data_dir_candidates() {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  if (const char* env = std::getenv("DRAFTLAB_DATA_DIR"); env && *env) out.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    out.push_back((bin.parent_path() / "share" / "draftlab" / "thesis").string());
    out.push_back((bin / "data" / "thesis").string());
  }
  return out;
}

std::optional<std::string> data_dir() {
  for (const auto& d : data_dir_candidates()) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) return d;
  }
  return std::nullopt;
}

std::string data_file(const std::string& name, const std::string& option) {
  for (const auto& d : data_dir_candidates()) {
    const auto path = std::filesystem::path(d) / name;
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) return path.string();
  }
  std::string looked;
  for (const auto& d : data_dir_candidates()) looked += "\n  " + d;
  throw InputError({name, std::nullopt, "--" + option},
                   "the study's data file is not found; looked in:" + looked +
                       "\ngive --" + option + " FILE, or set DRAFTLAB_DATA_DIR to the folder holding it");
}

}  // namespace draftlab::app
