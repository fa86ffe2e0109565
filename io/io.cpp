#include "io/io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace podia::io {

namespace fs = std::filesystem;

IoError::IoError(const fs::path& path, const std::string& what, int err)
    : std::runtime_error(path.string() + ": " + what + ": " + std::strerror(err)), err_(err) {}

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

}  // namespace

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
  slot_ = register_path(tmp_);  // before the file exists: a signal between the two removes nothing
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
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
  const int flags = O_WRONLY | O_APPEND | O_CLOEXEC | (create ? O_CREAT | O_EXCL : 0);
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

int remove_stale_temporaries(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!is_temporary_name(e.path().filename().string())) continue;
    remove_file(e.path());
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
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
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

// ---- TempGuard ----------------------------------------------------------------------------

TempGuard::TempGuard(fs::path p) : path_(std::move(p)), slot_(register_path(path_)) {}

TempGuard::~TempGuard() {
  if (slot_ == -2) return;
  ::unlink(path_.c_str());
  unregister_path(slot_);
}

void TempGuard::release() {
  unregister_path(slot_);
  slot_ = -2;
}

}  // namespace podia::io
