#pragma once
// A full disk for the store's tests, without root or a small filesystem: a SQLite VFS over the
// default one whose writes to files under one folder fail with SQLITE_FULL while that folder is
// set "full" (as the unix VFS reports ENOSPC). Installed as the default VFS, so the store's own
// connections use it unchanged. Header-only; link SQLite::SQLite3.
#include <sqlite3.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <string>

namespace draftlab::testing {

class FullDiskVfs {
 public:
  // Registers the VFS as the default (once per process).
  static void install() {
    static std::once_flag once;
    std::call_once(once, [] {
      sqlite3_initialize();
      real() = sqlite3_vfs_find(nullptr);
      static sqlite3_vfs vfs = *real();
      vfs.zName = "draftlab-full-disk";
      vfs.szOsFile = static_cast<int>(sizeof(File)) + real()->szOsFile;
      vfs.pNext = nullptr;
      vfs.xOpen = &open;
      vfs.xDelete = [](sqlite3_vfs*, const char* name, int sync) { return real()->xDelete(real(), name, sync); };
      vfs.xAccess = [](sqlite3_vfs*, const char* name, int flags, int* out) {
        return real()->xAccess(real(), name, flags, out);
      };
      vfs.xFullPathname = [](sqlite3_vfs*, const char* name, int n, char* out) {
        return real()->xFullPathname(real(), name, n, out);
      };
      sqlite3_vfs_register(&vfs, 1);
    });
  }
  // Writes to files whose path starts with `folder` fail while set; "" clears it. `code` is
  // what they fail with: SQLITE_FULL (ENOSPC), or SQLITE_IOERR_WRITE (EDQUOT, EIO).
  static void set_full(const std::string& folder, int code = SQLITE_FULL) {
    std::lock_guard<std::mutex> l(mutex());
    full_folder() = folder;
    failure_code() = code;
  }
  static long failed_writes() { return failures().load(); }

 private:
  struct File {
    sqlite3_file base;
    sqlite3_file* real;
    char path[512];
  };

  static sqlite3_vfs*& real() {
    static sqlite3_vfs* v = nullptr;
    return v;
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::string& full_folder() {
    static std::string f;
    return f;
  }
  static int& failure_code() {
    static int code = SQLITE_FULL;
    return code;
  }
  static std::atomic<long>& failures() {
    static std::atomic<long> n{0};
    return n;
  }
  static bool is_full(const File* f) {
    std::lock_guard<std::mutex> l(mutex());
    const std::string& folder = full_folder();
    return !folder.empty() && std::strncmp(f->path, folder.c_str(), folder.size()) == 0;
  }
  static sqlite3_file* inner(sqlite3_file* f) { return reinterpret_cast<File*>(f)->real; }

  static const sqlite3_io_methods* methods() {
    static const sqlite3_io_methods m = {
        3,
        [](sqlite3_file* f) { return inner(f)->pMethods->xClose(inner(f)); },
        [](sqlite3_file* f, void* p, int n, sqlite3_int64 o) { return inner(f)->pMethods->xRead(inner(f), p, n, o); },
        [](sqlite3_file* f, const void* p, int n, sqlite3_int64 o) {
          if (is_full(reinterpret_cast<File*>(f))) {
            ++failures();
            std::lock_guard<std::mutex> l(mutex());
            return failure_code();
          }
          return inner(f)->pMethods->xWrite(inner(f), p, n, o);
        },
        [](sqlite3_file* f, sqlite3_int64 size) { return inner(f)->pMethods->xTruncate(inner(f), size); },
        [](sqlite3_file* f, int flags) { return inner(f)->pMethods->xSync(inner(f), flags); },
        [](sqlite3_file* f, sqlite3_int64* size) { return inner(f)->pMethods->xFileSize(inner(f), size); },
        [](sqlite3_file* f, int l) { return inner(f)->pMethods->xLock(inner(f), l); },
        [](sqlite3_file* f, int l) { return inner(f)->pMethods->xUnlock(inner(f), l); },
        [](sqlite3_file* f, int* out) { return inner(f)->pMethods->xCheckReservedLock(inner(f), out); },
        [](sqlite3_file* f, int op, void* arg) { return inner(f)->pMethods->xFileControl(inner(f), op, arg); },
        [](sqlite3_file* f) { return inner(f)->pMethods->xSectorSize(inner(f)); },
        [](sqlite3_file* f) { return inner(f)->pMethods->xDeviceCharacteristics(inner(f)); },
        [](sqlite3_file* f, int page, int size, int extend, void volatile** p) {
          return inner(f)->pMethods->xShmMap(inner(f), page, size, extend, p);
        },
        [](sqlite3_file* f, int offset, int n, int flags) {
          return inner(f)->pMethods->xShmLock(inner(f), offset, n, flags);
        },
        [](sqlite3_file* f) { inner(f)->pMethods->xShmBarrier(inner(f)); },
        [](sqlite3_file* f, int del) { return inner(f)->pMethods->xShmUnmap(inner(f), del); },
        [](sqlite3_file* f, sqlite3_int64 o, int n, void** p) { return inner(f)->pMethods->xFetch(inner(f), o, n, p); },
        [](sqlite3_file* f, sqlite3_int64 o, void* p) { return inner(f)->pMethods->xUnfetch(inner(f), o, p); },
    };
    return &m;
  }

  static int open(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* file, int flags, int* out_flags) {
    File* f = reinterpret_cast<File*>(file);
    f->real = reinterpret_cast<sqlite3_file*>(f + 1);
    f->path[0] = '\0';
    if (name) {
      std::strncpy(f->path, name, sizeof f->path - 1);
      f->path[sizeof f->path - 1] = '\0';
    }
    const int rc = real()->xOpen(real(), name, f->real, flags, out_flags);
    // Ours whenever the real file has methods: SQLite then calls xClose, which must reach it.
    f->base.pMethods = f->real->pMethods ? methods() : nullptr;
    return rc;
  }
};

}  // namespace draftlab::testing
