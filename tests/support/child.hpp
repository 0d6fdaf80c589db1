#pragma once
// A child process for the end-to-end tests: run_process waits for it to end; the logging tests
// run the simulator and the logger side by side and signal or kill them at chosen moments.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace draftlab::testing {

class Child {
 public:
  // Starts exe with args; stdout and stderr go to files; stdin is a pipe when pipe_stdin,
  // /dev/null otherwise.
  Child(const std::string& exe, const std::vector<std::string>& args, bool pipe_stdin = false);
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();  // kills it if still running

  pid_t pid() const { return pid_; }
  void signal(int signo) const;
  void write_stdin(const std::string& text) const;
  void close_stdin();
  // Exit status (128 + signal when killed), or -1 when it did not end within timeout.
  int wait(std::chrono::milliseconds timeout);
  int wait();  // until it ends
  bool running();
  std::string out() const;
  std::string err() const;

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string out_path_, err_path_;
};

std::string slurp_file(const std::string& path);

// Polls until pred() holds or timeout passes; returns pred()'s last value.
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    struct timespec ts {0, 5'000'000};
    nanosleep(&ts, nullptr);
  }
  return true;
}

}  // namespace draftlab::testing
