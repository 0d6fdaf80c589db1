#pragma once
// Writing a whole file so that no reader, and no crash, ever sees half of it.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace draftlab {

// Writes `bytes` to a file beside `file` (same folder, so the rename stays on one file system),
// flushes it to disk and renames it over `file`: a run killed mid-write leaves the old file (or none),
// never half of the new one. The folder must exist. When the file cannot be created (or `file` is a
// folder): InputError naming the file and `field` (the option that named it) if `field` is given, else std::runtime_error; a
// failure after that (disk full) is std::runtime_error. The temporary is removed on failure.
void write_file_replacing(const std::filesystem::path& file, std::string_view bytes, const std::string& field = "");

// An advisory lock (flock) on a small file, held while this object lives, so that processes
// sharing a folder (MPI ranks, two runs on one cache) take turns at one piece of work. The
// kernel drops it when its holder dies, so a killed run never leaves a stale lock. The file is
// left in place (removing it would let a waiter lock a file no one else sees). On NFS, Linux
// maps flock onto the server's byte-range locks; Lustre needs its `flock` mount option.
class FileLock {
 public:
  // Blocks until held. std::runtime_error naming the file when it cannot be opened or locked.
  static FileLock wait(const std::filesystem::path& file);
  // Held at once, or nullopt when another holder has it.
  static std::optional<FileLock> try_take(const std::filesystem::path& file);
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace draftlab
