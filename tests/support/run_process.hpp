#pragma once
// Runs a binary end to end and captures what it printed, for the tests that go through the
// command line as a user would.
#include <string>
#include <vector>

namespace draftlab::testing {

struct ProcessResult {
  int exit_status = -1;
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::string& exe, const std::vector<std::string>& args);

}  // namespace draftlab::testing
