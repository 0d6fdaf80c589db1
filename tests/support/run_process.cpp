#include "run_process.hpp"

#include "child.hpp"

namespace draftlab::testing {

ProcessResult run_process(const std::string& exe, const std::vector<std::string>& args) {
  Child child(exe, args);
  ProcessResult r;
  r.exit_status = child.wait();
  r.out = child.out();
  r.err = child.err();
  return r;
}

}  // namespace draftlab::testing
