#include <QCoreApplication>
#include <QStringList>
#include <cstdio>
#include <cstring>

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
               "\nOptions:\n  -h, --help     this text\n  -v, --version  the version\n\n"
               "'draftlab COMMAND --help' describes a command. Exit status: 0 ok, 1 failure, 2 bad input.\n");
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication::setApplicationName("draftlab");
  QCoreApplication::setApplicationVersion(DRAFTLAB_VERSION);
  if (argc < 2) {
    print_usage(stderr);
    return draftlab::kExitBadInput;
  }
  const char* name = argv[1];
  if (!std::strcmp(name, "--help") || !std::strcmp(name, "-h") || !std::strcmp(name, "help")) {
    print_usage(stdout);
    return draftlab::kExitOk;
  }
  if (!std::strcmp(name, "--version") || !std::strcmp(name, "-v")) {
    std::printf("draftlab %s\n", DRAFTLAB_VERSION);
    return draftlab::kExitOk;
  }
  QStringList args;
  for (int i = 1; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);
  for (const auto& c : draftlab::app::commands())
    if (!std::strcmp(c.name, name)) return c.run(args);
  std::fprintf(stderr, "draftlab: unknown command '%s'\n\n", name);
  print_usage(stderr);
  return draftlab::kExitBadInput;
}
