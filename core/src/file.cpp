#include "draftlab/core/file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "draftlab/core/error.hpp"

namespace draftlab {

namespace {

// Closes the descriptor and removes the temporary unless released.
struct Temporary {
  std::filesystem::path path;
  int fd = -1;
  bool keep = false;
  ~Temporary() {
    if (fd >= 0) ::close(fd);
    if (!keep) {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  }
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int err) {
  throw std::runtime_error("cannot write " + file.string() + ": " + what + ": " + std::strerror(err));
}

}  // namespace

void write_file_replacing(const std::filesystem::path& file, std::string_view bytes, const std::string& field) {
  // A folder named as the file is the user's mistake, found before anything is written.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    if (!field.empty()) throw InputError({file.string(), std::nullopt, field}, "is a folder: give a file name");
    throw std::runtime_error("cannot write " + file.string() + ": it is a folder");
  }
  // The process id keeps two writers of one file (two runs sharing a cache) off each other's temporary.
  Temporary tmp{file};
  tmp.path += ".tmp." + std::to_string(::getpid());
  tmp.fd = ::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (tmp.fd < 0) {
    const int err = errno;
    if (!field.empty())
      throw InputError({file.string(), std::nullopt, field}, std::string("cannot create the file: ") + std::strerror(err));
    fail(file, "cannot create " + tmp.path.string(), err);
  }
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(tmp.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(file, "write", errno);
    done += static_cast<std::size_t>(n);
  }
  // Without the data on disk first, a power cut after the rename can leave an empty file.
  if (::fsync(tmp.fd) != 0) fail(file, "fsync", errno);
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) fail(file, "close", errno);
  if (std::rename(tmp.path.c_str(), file.c_str()) != 0) fail(file, "rename", errno);
  tmp.keep = true;
}

namespace {

// The lock file's descriptor, locked with `operation` (LOCK_EX, maybe | LOCK_NB); -1 when
// LOCK_NB found it held.
int lock_fd(const std::filesystem::path& file, int operation) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open the lock file " + file.string() + ": " + std::strerror(errno));
  while (::flock(fd, operation) != 0) {
    const int err = errno;
    if (err == EINTR) continue;
    ::close(fd);
    if (err == EWOULDBLOCK) return -1;
    throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(err));
  }
  return fd;
}

}  // namespace

FileLock FileLock::wait(const std::filesystem::path& file) { return FileLock(lock_fd(file, LOCK_EX)); }

std::optional<FileLock> FileLock::try_take(const std::filesystem::path& file) {
  const int fd = lock_fd(file, LOCK_EX | LOCK_NB);
  if (fd < 0) return std::nullopt;
  return FileLock(fd);
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

// Closing the descriptor releases the lock.
FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace draftlab
