#include "child.hpp"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace draftlab::testing {

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Child::Child(const std::string& exe, const std::vector<std::string>& args, bool pipe_stdin) {
  char out_path[] = "/tmp/draftlab-test-out-XXXXXX";
  char err_path[] = "/tmp/draftlab-test-err-XXXXXX";
  const int out_fd = mkstemp(out_path);
  const int err_fd = mkstemp(err_path);
  if (out_fd < 0 || err_fd < 0) throw std::runtime_error("mkstemp failed");
  out_path_ = out_path;
  err_path_ = err_path;
  int in_pipe[2] = {-1, -1};
  if (pipe_stdin && pipe(in_pipe) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    if (pipe_stdin) {
      dup2(in_pipe[0], 0);
      close(in_pipe[1]);
    } else {
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) dup2(devnull, 0);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  close(out_fd);
  close(err_fd);
  if (pipe_stdin) {
    close(in_pipe[0]);
    stdin_fd_ = in_pipe[1];
  }
}

Child::~Child() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (stdin_fd_ >= 0) close(stdin_fd_);
  unlink(out_path_.c_str());
  unlink(err_path_.c_str());
}

void Child::signal(int signo) const {
  if (!reaped_) ::kill(pid_, signo);
}

void Child::write_stdin(const std::string& text) const {
  if (stdin_fd_ < 0) throw std::runtime_error("no stdin pipe");
  if (::write(stdin_fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("write to child's stdin failed");
}

void Child::close_stdin() {
  if (stdin_fd_ >= 0) close(stdin_fd_);
  stdin_fd_ = -1;
}

bool Child::running() {
  if (reaped_) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    reaped_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  return true;
}

int Child::wait(std::chrono::milliseconds timeout) {
  wait_until([&] { return !running(); }, timeout);
  return reaped_ ? status_ : -1;
}

int Child::wait() {
  if (!reaped_) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    reaped_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return status_;
}

std::string Child::out() const { return slurp_file(out_path_); }
std::string Child::err() const { return slurp_file(err_path_); }

}  // namespace draftlab::testing
