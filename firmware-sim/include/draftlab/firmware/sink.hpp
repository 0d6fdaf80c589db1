#pragma once
// Where the simulated bytes go: a capture file, or any file descriptor (a pty master for the
// live-logger tests). Pacing replays the chunks at their times.
#include <string>
#include <vector>

#include "draftlab/firmware/generate.hpp"

namespace draftlab::firmware {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(const std::string& bytes) = 0;  // all or throw
};

class FileSink final : public ByteSink {
 public:
  explicit FileSink(const std::string& path);  // truncates
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void write(const std::string& bytes) override;

 private:
  int fd_;
  std::string path_;
};

// Writes to a descriptor it does not own.
class FdSink final : public ByteSink {
 public:
  explicit FdSink(int fd) : fd_(fd) {}
  void write(const std::string& bytes) override;

 private:
  int fd_;
};

enum class Pacing { as_fast_as_possible, real_time };

// Writes every chunk in order; with real_time, sleeps so each goes out at its time relative
// to the first chunk (divided by `speedup`).
void stream(const std::vector<Chunk>& chunks, ByteSink& sink, Pacing pacing, double speedup = 1.0);

}  // namespace draftlab::firmware
