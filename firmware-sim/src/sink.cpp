#include "draftlab/firmware/sink.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace draftlab::firmware {

namespace {

void write_all(int fd, const std::string& bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write to " + what + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

FileSink::FileSink(const std::string& path) : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)), path_(path) {
  if (fd_ < 0) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
}

FileSink::~FileSink() { ::close(fd_); }

void FileSink::write(const std::string& bytes) { write_all(fd_, bytes, path_); }

void FdSink::write(const std::string& bytes) { write_all(fd_, bytes, "descriptor " + std::to_string(fd_)); }

void stream(const std::vector<Chunk>& chunks, ByteSink& sink, Pacing pacing, double speedup) {
  if (chunks.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const double t0 = chunks.front().at_s;
  for (const auto& c : chunks) {
    if (pacing == Pacing::real_time) {
      const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>((c.at_s - t0) / speedup));
      std::this_thread::sleep_until(due);
    }
    sink.write(c.bytes);
  }
}

}  // namespace draftlab::firmware
