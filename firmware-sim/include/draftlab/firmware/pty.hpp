#pragma once
// The simulator on a pseudo-terminal, for the live logger: the profile's runs streamed in
// real time to a pty master, the slave path announced, and the fault a recorded capture
// cannot show: the device vanishing (the pty closed, as a USB adapter pulled out) and coming
// back under a new name, which a by-id style link (--link) follows.
#include <cstdio>
#include <string>

#include "draftlab/firmware/profile.hpp"

namespace draftlab::firmware {

// One pseudo-terminal, raw, its slave held open so the line settings persist and writes
// never fail while no reader is attached.
class PtyPort {
 public:
  explicit PtyPort(int baud);
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;
  ~PtyPort();
  const std::string& slave_path() const { return slave_path_; }
  void write(const std::string& bytes);

 private:
  int master_ = -1, slave_ = -1;
  std::string slave_path_;
};

struct PtyOptions {
  int baud = 9600;
  std::string link;        // a symlink kept pointing at the current slave (by-id stand-in)
  std::string truth_path;  // truth of every line as it was actually sent, flushed line by line
  double vanish_at_s = -1.0;  // seconds after streaming starts; negative: never
  double vanish_for_s = 1.0;
  double linger_s = 0.0;   // keep the pty open this long after the last run
  bool loop = false;       // stream the runs again and again until killed
};

// Streams the profile's runs back to back; prints "pty PATH" on `announce` whenever a pty
// (re)appears and "vanished" when it goes. Returns when done (never with loop), 0, or when
// SIGINT, SIGTERM or SIGHUP came, that signal's number. The link is removed on every ending,
// an exception's too, before the pty closes: a link left naming a closed pty would lead a
// logger onto whichever program gets that pty number next.
int serve_pty(const Profile& profile, const PtyOptions& options, std::FILE* announce);

}  // namespace draftlab::firmware
