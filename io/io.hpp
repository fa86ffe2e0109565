#pragma once
/// podia::io — every output podia writes goes through here (plain C++ over POSIX).
///
/// - `AtomicFile`: written under a hidden temporary name beside its final one
///   (`DIR/.NAME.podia.tmp`), then fsync, close, rename, fsync of the folder: a reader sees the
///   old file or the whole new one, never a part.
/// - `AppendFile`: the append-only checkpoint; each `append` is one checked write (a block of
///   whole rows), so a kill leaves a prefix of whole rows and at most one cut row.
/// - `FolderLock`: one podia per output folder (flock on `DIR/.podia.lock`).
/// - Temporaries are registered while they exist: SIGINT/SIGTERM remove them before the
///   process dies (`install_signal_cleanup`), and `remove_stale_temporaries` removes what a
///   kill -9 left.
/// Every failing call throws `IoError`, whose message is one line: the file, then strerror.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace podia::io {

/// An operating-system failure on one file: what() is "PATH: what failed: strerror(errno)".
class IoError : public std::runtime_error {
 public:
  IoError(const std::filesystem::path& path, const std::string& what, int err);
  int error() const { return err_; }

 private:
  int err_;
};

/// The temporary an AtomicFile of `final_path` writes: `.NAME.podia.tmp` in the same folder.
std::filesystem::path temporary_for(const std::filesystem::path& final_path);
/// Whether a file name is one of podia's temporaries (`.*.podia.tmp*`).
bool is_temporary_name(const std::string& name);

/// A file that appears whole or not at all. Nothing touches `final_path` before `commit`;
/// destroyed uncommitted (an exception, an early return), the temporary is removed.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes (buffered; written out in large checked writes).
  void write(std::string_view bytes);
  AtomicFile& operator<<(std::string_view bytes) {
    write(bytes);
    return *this;
  }
  AtomicFile& operator<<(const char* s) { return *this << std::string_view(s); }
  AtomicFile& operator<<(const std::string& s) { return *this << std::string_view(s); }
  AtomicFile& operator<<(char c) { return *this << std::string_view(&c, 1); }
  AtomicFile& operator<<(int v) { return *this << std::to_string(v); }
  AtomicFile& operator<<(long v) { return *this << std::to_string(v); }
  AtomicFile& operator<<(unsigned long v) { return *this << std::to_string(v); }
  /// Writes what is buffered, fsyncs, closes and renames into place; throws IoError on any
  /// failure (and the final name is then untouched).
  void commit();
  const std::filesystem::path& path() const { return final_; }

 private:
  void flush();
  std::filesystem::path final_, tmp_;
  std::string buf_;
  int fd_ = -1;
  int slot_ = -1;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through an AtomicFile.
void write_atomic(const std::filesystem::path& path, std::string_view bytes);

/// An append-only file (the sweep's checkpoint). Opens an existing file for appending, or
/// creates it when `create` (failing if it exists). Every `append` is written whole (a short
/// write is retried, an error throws); data reaches the disk with `sync` and at `close`.
class AppendFile {
 public:
  AppendFile(std::filesystem::path path, bool create);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(std::string_view bytes);
  /// fdatasync; `if_older_than_s` > 0 skips it when the last one was more recent than that.
  void sync(double if_older_than_s = 0);
  /// sync and close, checked.
  void close();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  double last_sync_ = 0;
};

/// Renames (checked), then fsyncs the target's folder so the rename itself is durable.
void rename_into_place(const std::filesystem::path& from, const std::filesystem::path& to);
/// Removes a file if it is there (checked: a failure other than "not there" throws).
void remove_file(const std::filesystem::path& path);
/// mkdir -p, checked.
void create_folders(const std::filesystem::path& dir);
/// Removes podia temporaries (`.*.podia.tmp*`) in `dir`, left by a kill -9; returns how many.
/// Call it only while holding the folder's lock.
int remove_stale_temporaries(const std::filesystem::path& dir);

/// Why `--out DIR` cannot be used, checked before any work: empty when it can (a folder that
/// is writable, or a path whose nearest existing parent is a writable folder).
std::string out_problem(const std::filesystem::path& dir);

/// One writer per folder: an exclusive flock on `DIR/.podia.lock`, taken at once or refused
/// (`locked()` false and `holder()` says why). Released, and the lock file removed, when
/// destroyed; a kill -9 leaves the file, unlocked, for the next podia to take.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool locked() const { return fd_ >= 0; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  int slot_ = -1;
};

/// SIGINT and SIGTERM remove every registered temporary and lock file, then end the process
/// with that signal (a non-zero exit). Call once, early in main.
void install_signal_cleanup();

/// Registers a path the signal handler removes (a temporary being written); returns a slot
/// for `unregister_path`, or -1 when the table is full (the path is then only cleaned by the
/// next run). Async-signal-safe to read; call from normal code only.
int register_path(const std::filesystem::path& p);
void unregister_path(int slot);

/// RAII registration of a temporary someone else writes (a movie through OpenCV): removed
/// on destruction unless `release`d, and by the signal handler.
class TempGuard {
 public:
  explicit TempGuard(std::filesystem::path p);
  ~TempGuard();
  TempGuard(const TempGuard&) = delete;
  TempGuard& operator=(const TempGuard&) = delete;
  void release();

 private:
  std::filesystem::path path_;
  int slot_ = -1;
};

}  // namespace podia::io
