#pragma once
/// podia::io — every output podia writes, and every input it reads, goes through here (plain
/// C++ over POSIX).
///
/// - `read_input`: a whole input file (config, states, profile, a table to redraw, a
///   checkpoint), refused unless it is a regular file under its size cap; every read checked.
/// - `AtomicFile`: written under a hidden temporary name beside its final one
///   (`DIR/.NAME.podia.tmp`), then fsync, close, rename, fsync of the folder: a reader sees the
///   old file or the whole new one, never a part.
/// - `AppendFile`: the append-only checkpoint; each `append` is one checked write (a block of
///   whole rows), so a kill leaves a prefix of whole rows and at most one cut row.
/// - `FolderLock`: one podia per output folder (flock on `DIR/.podia.lock`).
/// - Temporaries are registered while they exist: SIGINT/SIGTERM remove them before the
///   process dies (`install_signal_cleanup`), and `remove_stale_temporaries` removes what a
///   kill -9 left.
/// - Nothing is written through a symbolic link: temporaries are created O_EXCL|O_NOFOLLOW and
///   a link at a final name (or a folder podia makes) is refused.
/// Every failing call throws `IoError`, whose message is one line: the file, then strerror.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace podia::io {

/// An operating-system failure on one file: what() is "PATH: what failed: strerror(errno)".
class IoError : public std::runtime_error {
 public:
  IoError(const std::filesystem::path& path, const std::string& what, int err);
  /// A refusal that is not an OS error (a FIFO given as a config): "PATH: why"; error() is 0.
  IoError(const std::filesystem::path& path, const std::string& why);
  int error() const { return err_; }

 private:
  int err_;
};

// ---- inputs ----------------------------------------------------------------------------------

/// The size caps of read_input, by kind of input (a file over its cap is refused unread).
inline constexpr std::uint64_t kConfigBytes = std::uint64_t(16) << 20;  ///< TOML, identity and metadata JSON
inline constexpr std::uint64_t kDataBytes = std::uint64_t(1) << 30;     ///< initial-states and profile CSVs
inline constexpr std::uint64_t kTableBytes = std::uint64_t(16) << 30;   ///< results, cells, trajectory CSVs

/// Reads the whole of `path`, an input of kind `what` ("config", "sweep.initial_states_file",
/// ...). Opened without blocking and fstat-checked first: anything but a regular file (a
/// FIFO, a device, a folder, a socket) is refused naming its kind, and a file over
/// `max_bytes` is refused before a byte is read. Reads loop until read(2) returns 0 (a short
/// read is not the end), retrying EINTR; any error throws IoError "PATH: cannot read WHAT:
/// strerror" — never a silently shorter input.
std::string read_input(const std::filesystem::path& path, std::string_view what, std::uint64_t max_bytes);

/// 64-bit FNV-1a of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3): how an
/// input's content is recorded in a sweep's identity.
std::uint64_t fnv1a64(std::string_view bytes);
/// `fnv1a64` as 16 lower-case hex digits.
std::string fnv1a64_hex(std::string_view bytes);

/// `text` made safe for a one-line message: control bytes, DEL and bytes that are not UTF-8
/// become `\n`, `\t`, `\xNN`; at most `max_chars` characters are kept (then "...").
std::string printable(std::string_view text, std::size_t max_chars = 2000);

// ---- outputs ---------------------------------------------------------------------------------

/// Throws IoError when `path` is a symbolic link (podia writes only what it made, never
/// through a link planted at one of its names). Nothing there, or anything else, passes.
void refuse_link(const std::filesystem::path& path);

/// The temporary an AtomicFile of `final_path` writes: `.NAME.podia.tmp` in the same folder.
std::filesystem::path temporary_for(const std::filesystem::path& final_path);
/// Whether a file name is one of podia's temporaries (`.*.podia.tmp*`).
bool is_temporary_name(const std::string& name);

/// A file that appears whole or not at all. Nothing touches `final_path` before `commit`;
/// destroyed uncommitted (an exception, an early return), the temporary is removed. The
/// temporary is created O_EXCL|O_NOFOLLOW (a stale one of ours, a plain file, is replaced;
/// anything else at its name is refused), and a symbolic link at `final_path` is refused.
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
/// `root / rel`, made one folder at a time under `root` (which must exist): a component that
/// is a symbolic link, or is not a folder, is refused, so what podia writes there stays
/// inside `root`. Returns the path.
std::filesystem::path create_subfolders(const std::filesystem::path& root, const std::filesystem::path& rel);
/// Removes podia temporaries (`.*.podia.tmp*`) in `dir`, left by a kill -9; returns how many.
/// Call it only while holding the folder's lock.
int remove_stale_temporaries(const std::filesystem::path& dir);

/// Why `--out DIR` cannot be used, checked before any work: empty when it can (a folder that
/// is writable, or a path whose nearest existing parent is a writable folder).
std::string out_problem(const std::filesystem::path& dir);

/// One writer per folder: an exclusive flock on `DIR/.podia.lock` (opened O_NOFOLLOW: a link
/// there is refused), taken at once or refused (`locked()` false). Released, and the lock file removed, when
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

/// A file another library creates and writes by its name (a movie through OpenCV, which
/// opens it itself, O_TRUNC and all), kept to podia's rules by a private temporary folder:
/// `DIR/.NAME.podia.tmp.d/`, made new by podia (mkdir: a link or anything else planted at
/// that name is refused, never followed) and only podia's. The library writes `path()`
/// inside it; `commit` checks that is a plain file (not a link), fsyncs it, renames it to
/// `final_path` (a link there is refused) and removes the folder — every step checked,
/// IoError on failure, the final name untouched then. Destroyed uncommitted, the file and the
/// folder are removed (by the signal handler too).
class ForeignFile {
 public:
  explicit ForeignFile(std::filesystem::path final_path);
  ~ForeignFile();
  ForeignFile(const ForeignFile&) = delete;
  ForeignFile& operator=(const ForeignFile&) = delete;
  /// The file the library writes (the final name inside the private folder, so its extension,
  /// which picks the format, is the final one's).
  const std::filesystem::path& path() const { return file_; }
  /// Whether the library created the file at any time, even if it removed it again (OpenCV
  /// removes a movie whose header it could not write): told by inotify on the private folder.
  /// A writer that failed before touching the file (a missing codec) did not.
  bool was_created() const;
  /// Its size now, in bytes (0 when it does not exist).
  std::uint64_t size() const;
  void commit();

 private:
  std::filesystem::path final_, folder_, file_;
  int folder_slot_ = -1, file_slot_ = -1;
  int watch_ = -1;  ///< inotify fd watching the folder for IN_CREATE (-1 when none could be made)
  bool committed_ = false;
};

}  // namespace podia::io
