#include "draftlab/firmware/pty.hpp"

#include <pty.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "draftlab/core/time.hpp"
#include "draftlab/firmware/generate.hpp"

namespace draftlab::firmware {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

speed_t termios_speed(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: throw std::invalid_argument("baud " + std::to_string(baud) + " is not one the simulator offers");
  }
}

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Points `link` at `target` atomically, so a logger reopening it never sees it missing
// while the device is present.
void relink(const std::string& link, const std::string& target) {
  const fs::path tmp = link + ".new";
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_symlink(target, tmp);
  fs::rename(tmp, link);
}

// Removes the link when it goes out of scope, however serve_pty ends.
class LinkGuard {
 public:
  explicit LinkGuard(std::string link) : link_(std::move(link)) {}
  LinkGuard(const LinkGuard&) = delete;
  LinkGuard& operator=(const LinkGuard&) = delete;
  ~LinkGuard() {
    std::error_code ec;
    if (!link_.empty()) fs::remove(link_, ec);
  }

 private:
  std::string link_;
};

// Sleeps that a stop signal ends at once: the signals are blocked while streaming and taken
// with sigtimedwait, so the link is removed by the code, not left by a default death.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
    sigprocmask(SIG_BLOCK, &set_, &old_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals() { sigprocmask(SIG_SETMASK, &old_, nullptr); }

  // 0 once `until` is reached, or the number of the stop signal that came first.
  int sleep_until(Clock::time_point until) const {
    for (;;) {
      const auto left = until - Clock::now();
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      timespec ts{static_cast<time_t>(ns > 0 ? ns / 1'000'000'000 : 0), static_cast<long>(ns > 0 ? ns % 1'000'000'000 : 0)};
      const int s = sigtimedwait(&set_, nullptr, &ts);
      if (s > 0) return s;
      if (errno == EAGAIN || ns <= 0) return 0;  // timed out (EINTR: another signal; wait on)
    }
  }

 private:
  sigset_t set_{}, old_{};
};

class TruthWriter {
 public:
  explicit TruthWriter(const std::string& path) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
    std::fputs("seq,run,line,sent_at_utc,sent_at_s,kind,kN\n", file_);
    std::fflush(file_);
  }
  ~TruthWriter() {
    if (file_) std::fclose(file_);
  }
  TruthWriter(const TruthWriter&) = delete;
  TruthWriter& operator=(const TruthWriter&) = delete;
  void line(std::size_t run, const TruthLine& l, double sent_at_s) {
    if (!file_) return;
    ++seq_;
    char kN[32] = "";
    if (l.kind != TruthLine::Kind::garbage) std::snprintf(kN, sizeof kN, "%.9g", l.kN);
    std::fprintf(file_, "%llu,%zu,%llu,%s,%.6f,%s,%s\n", static_cast<unsigned long long>(seq_), run + 1,
                 static_cast<unsigned long long>(l.line), format_utc(sent_at_s).c_str(), sent_at_s,
                 to_string(l.kind), kN);
    std::fflush(file_);  // a test reads it while the simulator runs
  }

 private:
  std::FILE* file_ = nullptr;
  unsigned long long seq_ = 0;
};

}  // namespace

PtyPort::PtyPort(int baud) {
  char name[256];
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0)
    throw std::runtime_error(std::string("openpty failed: ") + std::strerror(errno));
  slave_path_ = name;
  termios t{};
  tcgetattr(slave_, &t);
  cfmakeraw(&t);  // no echo back into the master, no CR/LF translation
  cfsetispeed(&t, termios_speed(baud));
  cfsetospeed(&t, termios_speed(baud));
  tcsetattr(slave_, TCSANOW, &t);
}

PtyPort::~PtyPort() {
  ::close(master_);
  ::close(slave_);
}

void PtyPort::write(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write to the pty: " + std::string(std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
}

int serve_pty(const Profile& profile, const PtyOptions& options, std::FILE* announce) {
  const StopSignals signals;
  auto appear = [&] {
    auto port = std::make_unique<PtyPort>(options.baud);
    if (!options.link.empty()) relink(options.link, port->slave_path());
    std::fprintf(announce, "pty %s\n", port->slave_path().c_str());
    std::fflush(announce);
    return port;
  };
  TruthWriter truth(options.truth_path);
  std::unique_ptr<PtyPort> port;
  const LinkGuard link_guard(options.link);  // declared after the port: removed before it closes
  port = appear();
  const auto start = Clock::now();
  auto since_start_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const bool vanishes = options.vanish_at_s >= 0.0;
  auto offset = Clock::duration::zero();  // where the current run starts, relative to `start`
  do {
    for (std::size_t r = 0; r < profile.runs.size(); ++r) {
      const RunStream s = render_run(profile, r);
      if (s.chunks.empty()) continue;
      const double t0 = s.chunks.front().at_s;
      std::uint64_t sent = 0;
      std::size_t next_line = 0;
      Clock::time_point due = start + offset;
      for (const Chunk& c : s.chunks) {
        due = start + offset +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.at_s - t0));
        if (const int signo = signals.sleep_until(due)) return signo;
        const double t = since_start_s();
        const bool gone = vanishes && t >= options.vanish_at_s && t < options.vanish_at_s + options.vanish_for_s;
        if (gone && port) {
          // The link goes before the pty closes: a closed pty's number is free for the next
          // openpty anywhere on the machine, and a link still naming it would lead a reopening
          // logger to someone else's terminal.
          std::error_code ec;
          if (!options.link.empty()) fs::remove(options.link, ec);
          port.reset();  // both ends closed: the reader sees end of stream
          std::fputs("vanished\n", announce);
          std::fflush(announce);
        } else if (!gone && !port) {
          port = appear();
        }
        sent += c.bytes.size();
        // Stamped before the write: a reader may see the bytes before write() returns.
        const double sent_at_s = wall_now_s();
        if (port) port->write(c.bytes);
        // A line counts as sent when the chunk holding its last byte went out; lines due
        // while the device was gone were never sent.
        while (next_line < s.lines.size() && s.lines[next_line].end_offset <= sent) {
          if (port) truth.line(r, s.lines[next_line], sent_at_s);
          ++next_line;
        }
      }
      offset = due - start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(1.0 / profile.rate_hz));
    }
  } while (options.loop);
  if (!port) port = appear();
  return signals.sleep_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(options.linger_s)));
}

}  // namespace draftlab::firmware
