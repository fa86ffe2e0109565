#include "io/io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace podia::io {

namespace fs = std::filesystem;

IoError::IoError(const fs::path& path, const std::string& what, int err)
    : std::runtime_error(path.string() + ": " + what + ": " + std::strerror(err)), err_(err) {}

IoError::IoError(const fs::path& path, const std::string& why)
    : std::runtime_error(path.string() + ": " + why), err_(0) {}

namespace {

// ---- the signal handler's table of paths to remove ----------------------------------------
// Fixed storage (a handler may not allocate): a slot is claimed with a compare-exchange, its
// path copied in, then marked live; the handler only reads live slots.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 live
  char path[kPathMax];
};
Slot g_slots[kSlots];

extern "C" void on_fatal_signal(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  for (Slot& s : g_slots)  // then the (now empty) temporary folders (ForeignFile)
    if (s.state.load(std::memory_order_acquire) == 2) ::rmdir(s.path);
  // then die of the signal itself, so the parent sees how the process ended
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// write(2) until every byte is out; EINTR is retried, anything else throws.
void write_all(int fd, const fs::path& path, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, "write failed", errno);
    }
    if (n == 0) throw IoError(path, "write failed", EIO);
    bytes.remove_prefix(std::size_t(n));
  }
}

/// fsync of a folder, so a rename into it is durable. Folders that refuse it (some network
/// file systems answer EINVAL) are not an error: the rename itself has happened.
void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && err != EROFS) throw IoError(dir, "fsync of the folder failed", err);
}

/// A temporary made new, never an old file opened again: O_EXCL refuses anything at the name,
/// a link included (O_NOFOLLOW). A stale temporary of ours (a plain file a kill left) is
/// removed and made anew. Returns the fd, or -1 with errno set.
int create_new(const fs::path& tmp) {
  constexpr int flags = O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), flags, 0644);
  if (fd < 0 && errno == EEXIST) {
    struct stat st {};
    if (::lstat(tmp.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(tmp.c_str()) == 0)
      fd = ::open(tmp.c_str(), flags, 0644);
    else
      errno = EEXIST;
  }
  return fd;
}

/// What a file that is not a regular one is, for a refusal.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

/// Closes an fd on every way out of a scope.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

// ---- inputs -------------------------------------------------------------------------------

std::string read_input(const fs::path& path, std::string_view what, std::uint64_t max_bytes) {
  const std::string cannot = "cannot read " + std::string(what);
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused just below)
  const Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK)};
  if (f.fd < 0) throw IoError(path, cannot, errno);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw IoError(path, cannot, errno);
  if (!S_ISREG(st.st_mode))
    throw IoError(path, std::string(what) + " is " + kind_of(st.st_mode) + ", not a regular file");
  const auto too_big = [&](std::uint64_t n) {
    return IoError(path, std::string(what) + " is " + std::to_string(n) + " bytes, over its cap of " +
                             std::to_string(max_bytes));
  };
  if (std::uint64_t(st.st_size) > max_bytes) throw too_big(std::uint64_t(st.st_size));
  const int fl = ::fcntl(f.fd, F_GETFL);  // a regular file: blocking reads again
  if (fl < 0 || ::fcntl(f.fd, F_SETFL, fl & ~O_NONBLOCK) != 0) throw IoError(path, cannot, errno);
  std::string text(std::size_t(st.st_size) + 1, '\0');  // one spare byte: a file that grew is seen
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (got > max_bytes) throw too_big(got);
      text.resize(std::min<std::uint64_t>(2 * got + 4096, max_bytes + 1));
    }
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, cannot, errno);
    }
    if (n == 0) break;  // the end: only read(2) returning 0 says so, never a short read
    got += std::size_t(n);
  }
  if (got > max_bytes) throw too_big(got);
  text.resize(got);
  return text;
}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string fnv1a64_hex(std::string_view bytes) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return s;
}

std::string printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    // a whole UTF-8 sequence passes as it is; a byte that does not start one is escaped
    std::size_t len = c < 0x80                ? 1
                      : c >= 0xc2 && c < 0xe0 ? 2
                      : c >= 0xe0 && c < 0xf0 ? 3
                      : c >= 0xf0 && c < 0xf5 ? 4
                                              : 0;
    for (std::size_t k = 1; len > 1 && k < len; ++k)
      if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) len = 0;
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (len == 0 || c < 0x20 || c == 0x7f) {
      char b[5];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
      len = 1;
    } else {
      out.append(text.substr(i, len));
    }
    i += len;
  }
  return out;
}

// ---- outputs ------------------------------------------------------------------------------

void refuse_link(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
    throw IoError(path,
                  "is a symbolic link; podia does not write through one (remove it, or use another --out)");
}

int register_path(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
      g_slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void unregister_path(int slot) {
  if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(0, std::memory_order_release);
}

void install_signal_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_fatal_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

fs::path temporary_for(const fs::path& final_path) {
  const std::string name = final_path.filename().string();
  return final_path.parent_path() / ((name[0] == '.' ? "" : ".") + name + ".podia.tmp");
}

bool is_temporary_name(const std::string& name) {
  return name.size() > 1 && name[0] == '.' && name.find(".podia.tmp") != std::string::npos;
}

// ---- AtomicFile ---------------------------------------------------------------------------

AtomicFile::AtomicFile(fs::path final_path) : final_(std::move(final_path)), tmp_(temporary_for(final_)) {
  refuse_link(final_);
  slot_ = register_path(tmp_);  // before the file exists: a signal between the two removes nothing
  fd_ = create_new(tmp_);
  if (fd_ < 0) {
    const int err = errno;
    unregister_path(slot_);
    throw IoError(final_, "cannot create its temporary " + tmp_.filename().string(), err);
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(tmp_.c_str());
  unregister_path(slot_);
}

void AtomicFile::flush() {
  write_all(fd_, final_, buf_);
  buf_.clear();
}

void AtomicFile::write(std::string_view bytes) {
  buf_.append(bytes);
  if (buf_.size() >= (std::size_t(1) << 22)) flush();
}

void AtomicFile::commit() {
  flush();
  if (::fsync(fd_) != 0) throw IoError(final_, "fsync failed", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw IoError(final_, "close failed", errno);
  refuse_link(final_);  // again: a link planted while the file was written is not replaced either
  if (::rename(tmp_.c_str(), final_.c_str()) != 0) throw IoError(final_, "cannot rename into place", errno);
  committed_ = true;
  unregister_path(slot_);
  sync_folder(final_.parent_path());
}

void write_atomic(const fs::path& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

// ---- AppendFile ---------------------------------------------------------------------------

AppendFile::AppendFile(fs::path path, bool create) : path_(std::move(path)) {
  const int flags = O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW | (create ? O_CREAT | O_EXCL : 0);
  fd_ = ::open(path_.c_str(), flags, 0644);
  if (fd_ < 0) throw IoError(path_, create ? "cannot create" : "cannot open for appending", errno);
  last_sync_ = now_s();
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(std::string_view bytes) { write_all(fd_, path_, bytes); }

void AppendFile::sync(double if_older_than_s) {
  const double t = now_s();
  if (if_older_than_s > 0 && t - last_sync_ < if_older_than_s) return;
  if (::fdatasync(fd_) != 0) throw IoError(path_, "fdatasync failed", errno);
  last_sync_ = t;
}

void AppendFile::close() {
  if (fd_ < 0) return;
  sync();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw IoError(path_, "close failed", errno);
}

// ---- folders ------------------------------------------------------------------------------

void rename_into_place(const fs::path& from, const fs::path& to) {
  refuse_link(to);
  if (::rename(from.c_str(), to.c_str()) != 0)
    throw IoError(to, "cannot rename " + from.filename().string() + " into place", errno);
  sync_folder(to.parent_path());
}

void remove_file(const fs::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) throw IoError(path, "cannot remove", errno);
}

void create_folders(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, "cannot create the folder", ec.value());
}

fs::path create_subfolders(const fs::path& root, const fs::path& rel) {
  fs::path p = root;
  for (const fs::path& part : rel) {
    p /= part;
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) throw IoError(p, "cannot check the folder", errno);
      if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST)
        throw IoError(p, "cannot create the folder", errno);
      if (::lstat(p.c_str(), &st) != 0) throw IoError(p, "cannot check the folder", errno);
    }
    if (S_ISLNK(st.st_mode))
      throw IoError(p,
                    "is a symbolic link; podia does not write through one (remove it, or use another --out)");
    if (!S_ISDIR(st.st_mode)) throw IoError(p, "exists and is not a folder");
  }
  return p;
}

int remove_stale_temporaries(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!is_temporary_name(e.path().filename().string())) continue;
    if (e.is_directory() && !e.is_symlink()) {  // a ForeignFile's private folder
      std::error_code rm;
      fs::remove_all(e.path(), rm);
      if (rm) throw IoError(e.path(), "cannot remove", rm.value());
    } else {
      remove_file(e.path());
    }
    ++n;
  }
  if (ec) throw IoError(dir, "cannot list the folder", ec.value());
  return n;
}

std::string out_problem(const fs::path& dir) {
  std::error_code ec;
  fs::path p = dir.empty() ? fs::path(".") : dir;
  const auto st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) return "exists and is not a folder";
    if (::access(p.c_str(), W_OK | X_OK) != 0) return std::string("is not writable: ") + std::strerror(errno);
    return "";
  }
  // the nearest existing parent must be a folder we can create in
  fs::path parent = fs::absolute(p, ec).parent_path();
  while (!parent.empty() && !fs::exists(parent, ec) && parent != parent.root_path())
    parent = parent.parent_path();
  if (parent.empty()) parent = "/";
  if (!fs::is_directory(parent, ec)) return "cannot be created: " + parent.string() + " is not a folder";
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    return "cannot be created in " + parent.string() + ": " + std::strerror(errno);
  return "";
}

// ---- FolderLock ---------------------------------------------------------------------------

FolderLock::FolderLock(const fs::path& dir) : path_(dir / ".podia.lock") {
  // The lock file is removed at release; a podia that opened it just before that holds the
  // old inode, so after locking it checks that the path still names the file it locked.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(path_, "cannot create the lock file", errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) return;  // another podia holds it
      throw IoError(path_, "cannot lock", err);
    }
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) == 0 && ::stat(path_.c_str(), &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev) {
      fd_ = fd;
      slot_ = register_path(path_);
      return;
    }
    ::close(fd);  // the file was replaced under us: try the new one
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  unregister_path(slot_);
  ::unlink(path_.c_str());  // while still locked, so no one can take the old inode
  ::close(fd_);
}

// ---- ForeignFile --------------------------------------------------------------------------

ForeignFile::ForeignFile(fs::path final_path)
    : final_(std::move(final_path)),
      folder_(final_.parent_path() / ("." + final_.filename().string() + ".podia.tmp.d")),
      file_(folder_ / final_.filename()) {
  refuse_link(final_);
  file_slot_ = register_path(file_);  // the handler unlinks files first, then removes folders
  folder_slot_ = register_path(folder_);
  // a stale one of ours (a kill -9 in the middle of a movie) is a real folder: removed first
  struct stat st {};
  if (::lstat(folder_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::error_code ec;
    fs::remove_all(folder_, ec);
  }
  if (::mkdir(folder_.c_str(), 0700) != 0) {
    const int err = errno;
    unregister_path(file_slot_);
    unregister_path(folder_slot_);
    throw IoError(final_, "cannot create its temporary folder " + folder_.filename().string(), err);
  }
  watch_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (watch_ >= 0 && ::inotify_add_watch(watch_, folder_.c_str(), IN_CREATE) < 0) {
    ::close(watch_);
    watch_ = -1;
  }
}

ForeignFile::~ForeignFile() {
  if (watch_ >= 0) ::close(watch_);
  if (!committed_) ::unlink(file_.c_str());
  ::rmdir(folder_.c_str());
  unregister_path(file_slot_);
  unregister_path(folder_slot_);
}

bool ForeignFile::was_created() const {
  struct stat st {};
  if (::lstat(file_.c_str(), &st) == 0) return true;
  if (watch_ < 0) return false;  // no inotify: only what is there now can be told
  alignas(struct inotify_event) char events[4096];
  const ssize_t n = ::read(watch_, events, sizeof events);  // nonblocking: any event is a creation
  return n > 0;
}

std::uint64_t ForeignFile::size() const {
  struct stat st {};
  return ::lstat(file_.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

void ForeignFile::commit() {
  const Fd f{::open(file_.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC)};
  if (f.fd < 0) throw IoError(final_, "cannot open its temporary " + file_.string(), errno);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw IoError(final_, "cannot check its temporary", errno);
  if (!S_ISREG(st.st_mode)) throw IoError(final_, "its temporary " + file_.string() + " is not a plain file");
  if (::fsync(f.fd) != 0) throw IoError(final_, "fsync failed", errno);
  refuse_link(final_);
  if (::rename(file_.c_str(), final_.c_str()) != 0) throw IoError(final_, "cannot rename into place", errno);
  committed_ = true;
  sync_folder(final_.parent_path());
}

}  // namespace podia::io
