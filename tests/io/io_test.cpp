// io/io.hpp: atomic files, the append-only checkpoint, the folder lock, stale temporaries and
// the SIGTERM cleanup, each with the failure it guards against.
#include "io/io.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using podia::io::AppendFile;
using podia::io::AtomicFile;
using podia::io::FolderLock;
using podia::io::IoError;

struct Scratch {
  fs::path root;
  explicit Scratch(const std::string& name) {
    root = fs::temp_directory_path() / ("podia_io_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Scratch() { fs::remove_all(root); }
  std::set<std::string> names() const {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(root)) s.insert(e.path().filename().string());
    return s;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, AppearsOnlyAtCommitAndWhole) {
  Scratch s("commit");
  const fs::path f = s.root / "a.csv";
  {
    AtomicFile a(f);
    a << "x," << 42 << '\n';
    EXPECT_FALSE(fs::exists(f)) << "nothing at the final name before commit";
    EXPECT_EQ(s.names(), (std::set<std::string>{".a.csv.podia.tmp"}));
    a.commit();
  }
  EXPECT_EQ(slurp(f), "x,42\n");
  EXPECT_EQ(s.names(), (std::set<std::string>{"a.csv"}));
}

TEST(AtomicFile, UncommittedLeavesTheOldFileAndNoTemporary) {
  Scratch s("abandon");
  const fs::path f = s.root / "a.csv";
  podia::io::write_atomic(f, "old\n");
  {
    AtomicFile a(f);
    a << "new, but never committed";
  }
  EXPECT_EQ(slurp(f), "old\n");
  EXPECT_EQ(s.names(), (std::set<std::string>{"a.csv"}));
}

TEST(AtomicFile, AMissingFolderIsAnIoErrorNamingTheFileAndTheOsError) {
  Scratch s("missing");
  try {
    AtomicFile a(s.root / "no" / "such" / "a.csv");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find((s.root / "no" / "such" / "a.csv").string()), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
    EXPECT_EQ(e.error(), ENOENT);
  }
}

TEST(AppendFile, AFullDiskIsAnErrorNotASilentShortFile) {
  // /dev/full answers every write with ENOSPC
  AppendFile f("/dev/full", false);
  try {
    f.append("a row\n");
    FAIL() << "the write to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.error(), ENOSPC);
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(AppendFile, AppendsAndNeverTruncates) {
  Scratch s("append");
  const fs::path f = s.root / "ck";
  {
    AppendFile a(f, true);
    a.append("h\n");
    a.close();
  }
  EXPECT_THROW(AppendFile(f, true), IoError) << "create must not replace a checkpoint";
  {
    AppendFile a(f, false);
    a.append("1\n");
    a.sync();
    a.append("2\n");
    a.close();
  }
  EXPECT_EQ(slurp(f), "h\n1\n2\n");
}

TEST(FolderLock, OneHolderAtATimeAndTheFileGoesWithIt) {
  Scratch s("lock");
  {
    FolderLock a(s.root);
    ASSERT_TRUE(a.locked());
    FolderLock b(s.root);  // a second open file description: flock refuses it, even in this process
    EXPECT_FALSE(b.locked());
    EXPECT_TRUE(fs::exists(s.root / ".podia.lock"));
  }
  EXPECT_FALSE(fs::exists(s.root / ".podia.lock")) << "released locks leave no file";
  // a lock file left by a kill -9 is taken over: it exists, but no one holds it
  { std::ofstream(s.root / ".podia.lock") << ""; }
  FolderLock c(s.root);
  EXPECT_TRUE(c.locked());
}

TEST(StaleTemporaries, OnlyPodiasOwnAreRemoved) {
  Scratch s("stale");
  for (const char* n : {".results.csv.podia.tmp", ".run.podia.tmp.mp4", "mine.tmp", ".hidden", "results.csv"})
    std::ofstream(s.root / n) << "x";
  EXPECT_EQ(podia::io::remove_stale_temporaries(s.root), 2);
  EXPECT_EQ(s.names(), (std::set<std::string>{"mine.tmp", ".hidden", "results.csv"}));
}

TEST(OutProblem, NamesWhatIsWrongBeforeAnyWork) {
  Scratch s("out");
  std::ofstream(s.root / "file") << "x";
  EXPECT_EQ(podia::io::out_problem(s.root), "");
  EXPECT_EQ(podia::io::out_problem(s.root / "new" / "deeper"), "");
  EXPECT_NE(podia::io::out_problem(s.root / "file").find("not a folder"), std::string::npos);
  EXPECT_NE(podia::io::out_problem(s.root / "file" / "sub").find("is not a folder"), std::string::npos);
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directories(s.root / "ro");
    fs::permissions(s.root / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_NE(podia::io::out_problem(s.root / "ro").find("not writable"), std::string::npos);
    fs::permissions(s.root / "ro", fs::perms::owner_all);
  }
}

TEST(SignalCleanup, SigtermRemovesTemporariesAndLockThenDiesOfTheSignal) {
  Scratch s("signal");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    podia::io::install_signal_cleanup();
    FolderLock lock(s.root);
    AtomicFile a(s.root / "a.csv");
    a << "half written";
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(s.names().empty()) << "left: " << *s.names().begin();
}

}  // namespace
