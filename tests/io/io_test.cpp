// io/io.hpp: atomic files, the append-only checkpoint, the folder lock, stale temporaries, the
// SIGTERM cleanup, the one input reader and the refusal of links, each with the failure it
// guards against.
#include "io/io.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using podia::io::AppendFile;
using podia::io::AtomicFile;
using podia::io::FolderLock;
using podia::io::IoError;
using podia::io::read_input;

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
  fs::create_directories(s.root / ".run.mp4.podia.tmp.d");  // a movie's private folder, half written
  std::ofstream(s.root / ".run.mp4.podia.tmp.d" / "run.mp4") << "x";
  EXPECT_EQ(podia::io::remove_stale_temporaries(s.root), 3);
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

// ---- read_input ------------------------------------------------------------------------------

/// The IoError `f` throws ("" when it throws none).
template <class F>
std::string io_error(F f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadInput, ReadsARegularFileWholeAndByteForByte) {
  Scratch s("read");
  std::string big(3 << 20, 'a');  // more than one read(2)'s worth
  for (std::size_t i = 0; i < big.size(); i += 4099) big[i] = char(i % 251);
  std::ofstream(s.root / "big", std::ios::binary) << big;
  EXPECT_EQ(read_input(s.root / "big", "the test file", big.size()), big);
  std::ofstream(s.root / "empty") << "";
  EXPECT_EQ(read_input(s.root / "empty", "the test file", 10), "");
}

TEST(ReadInput, RefusesEverySpecialFileByItsKindWithoutBlocking) {
  Scratch s("special");
  ASSERT_EQ(::mkfifo((s.root / "fifo").c_str(), 0644), 0);  // opened for reading, it would wait for a writer
  fs::create_directories(s.root / "folder");
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {s.root / "fifo", "is a FIFO (named pipe), not a regular file"},
      {s.root / "folder", "is a folder"},
      {"/dev/zero", "is a character device"},
      {"/dev/null", "is a character device"}};
  for (const auto& [path, kind] : cases) {
    const std::string e = io_error([&] { read_input(path, "the states", 1 << 20); });
    EXPECT_NE(e.find(path.string() + ": the states " + kind), std::string::npos) << path << ": " << e;
  }
  // a link to a device is the device
  fs::create_symlink("/dev/zero", s.root / "zero");
  EXPECT_NE(io_error([&] { read_input(s.root / "zero", "x", 1 << 20); }).find("character device"),
            std::string::npos);
}

TEST(ReadInput, AFileOverItsCapIsRefusedBeforeItIsRead) {
  Scratch s("cap");
  std::ofstream(s.root / "f") << std::string(101, 'x');
  EXPECT_EQ(read_input(s.root / "f", "x", 101).size(), 101u);
  const std::string e = io_error([&] { read_input(s.root / "f", "the config", 100); });
  EXPECT_NE(e.find("the config is 101 bytes, over its cap of 100"), std::string::npos) << e;
}

TEST(ReadInput, AnOsErrorNamesTheFileTheInputAndTheError) {
  Scratch s("missing_input");
  try {
    read_input(s.root / "none.toml", "the config", 100);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              (s.root / "none.toml").string() + ": cannot read the config: No such file or directory");
    EXPECT_EQ(e.error(), ENOENT);
  }
  if (::geteuid() != 0) {  // root reads anything
    std::ofstream(s.root / "locked") << "x";
    fs::permissions(s.root / "locked", fs::perms::none);
    EXPECT_NE(io_error([&] { read_input(s.root / "locked", "x", 100); }).find("Permission denied"),
              std::string::npos);
  }
}

TEST(ContentHash, Fnv1a64MatchesItsPublishedValues) {
  EXPECT_EQ(podia::io::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(podia::io::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(podia::io::fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(podia::io::fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_NE(podia::io::fnv1a64("0,0.1\n"), podia::io::fnv1a64("0,0.2\n"));
}

TEST(Printable, EscapesControlBytesAndBrokenUtf8KeepsTextAndCutsLongInput) {
  using podia::io::printable;
  EXPECT_EQ(printable("plain, text"), "plain, text");
  EXPECT_EQ(printable("a\nb\tc\r"), "a\\nb\\tc\\r");
  EXPECT_EQ(printable(std::string("x\0y\x01\x7f", 5)), "x\\x00y\\x01\\x7f");
  EXPECT_EQ(printable("caf\xc3\xa9"), "caf\xc3\xa9") << "whole UTF-8 passes";
  EXPECT_EQ(printable("\xff\xc3("), "\\xff\\xc3(") << "bytes that are not UTF-8 are escaped";
  EXPECT_EQ(printable(std::string(50, 'z'), 10), std::string(10, 'z') + "...");
  EXPECT_EQ(printable(std::string(10, 'z'), 10), std::string(10, 'z'));
}

// ---- links --------------------------------------------------------------------------------------

TEST(Links, AnAtomicFileRefusesALinkAtItsFinalNameAndLeavesTheTargetAlone) {
  Scratch s("link_final");
  std::ofstream(s.root / "target") << "precious\n";
  fs::create_symlink(s.root / "target", s.root / "a.csv");
  const std::string e = io_error([&] { podia::io::write_atomic(s.root / "a.csv", "new\n"); });
  EXPECT_NE(e.find("a.csv: is a symbolic link"), std::string::npos) << e;
  EXPECT_EQ(slurp(s.root / "target"), "precious\n");
  EXPECT_TRUE(fs::is_symlink(s.root / "a.csv"));
  EXPECT_EQ(s.names(), (std::set<std::string>{"target", "a.csv"})) << "no temporary left";
}

TEST(Links, ALinkPlantedAtATemporarysNameIsNeverWrittenThrough) {
  Scratch s("link_tmp");
  std::ofstream(s.root / "target") << "precious\n";
  fs::create_symlink(s.root / "target", s.root / ".a.csv.podia.tmp");  // O_TRUNC would have emptied it
  const std::string e = io_error([&] { AtomicFile a(s.root / "a.csv"); });
  EXPECT_NE(e.find("cannot create its temporary"), std::string::npos) << e;
  EXPECT_NE(e.find("File exists"), std::string::npos) << e;
  EXPECT_EQ(slurp(s.root / "target"), "precious\n");
  // a stale temporary of ours, a plain file, is replaced
  fs::remove(s.root / ".a.csv.podia.tmp");
  std::ofstream(s.root / ".a.csv.podia.tmp") << "left by a kill -9";
  podia::io::write_atomic(s.root / "a.csv", "new\n");
  EXPECT_EQ(slurp(s.root / "a.csv"), "new\n");
  EXPECT_EQ(s.names(), (std::set<std::string>{"target", "a.csv"}));
}

TEST(Links, TheLockAndTheCheckpointAreNotOpenedThroughALink) {
  Scratch s("link_lock");
  fs::create_directories(s.root / "out");
  std::ofstream(s.root / "target") << "precious\n";
  fs::create_symlink(s.root / "target", s.root / "out" / ".podia.lock");
  EXPECT_NE(io_error([&] { FolderLock l(s.root / "out"); }).find("Too many levels of symbolic links"),
            std::string::npos);
  fs::create_symlink(s.root / "target", s.root / "out" / "ck");
  EXPECT_THROW(AppendFile(s.root / "out" / "ck", false), IoError);
  EXPECT_EQ(slurp(s.root / "target"), "precious\n");
}

TEST(Links, CreateSubfoldersRefusesALinkOnTheWay) {
  Scratch s("link_sub");
  fs::create_directories(s.root / "report" / "runs");
  fs::create_directories(s.root / "elsewhere");
  EXPECT_EQ(podia::io::create_subfolders(s.root / "report", "runs/walker2"),
            s.root / "report" / "runs" / "walker2");
  EXPECT_TRUE(fs::is_directory(s.root / "report" / "runs" / "walker2"));
  fs::create_directory_symlink(s.root / "elsewhere", s.root / "report" / "sweep");
  const std::string e = io_error([&] { podia::io::create_subfolders(s.root / "report", "sweep/inner"); });
  EXPECT_NE(e.find("report/sweep: is a symbolic link"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_empty(s.root / "elsewhere"));
  std::ofstream(s.root / "report" / "afile") << "x";
  EXPECT_NE(io_error([&] { podia::io::create_subfolders(s.root / "report", "afile"); }).find("not a folder"),
            std::string::npos);
}

TEST(ForeignFile, LivesInAPrivateFolderCommitsByRenameAndLeavesNothing) {
  Scratch s("foreign");
  {
    podia::io::ForeignFile f(s.root / "m.mp4");
    EXPECT_EQ(f.path(), s.root / ".m.mp4.podia.tmp.d" / "m.mp4");
    EXPECT_FALSE(f.was_created());
    std::ofstream(f.path(), std::ios::binary) << "frames";  // as another library writes it, by name
    EXPECT_TRUE(f.was_created());
    EXPECT_EQ(f.size(), 6u);
    f.commit();
  }
  EXPECT_EQ(slurp(s.root / "m.mp4"), "frames");
  EXPECT_EQ(s.names(), (std::set<std::string>{"m.mp4"}));
  {  // abandoned: the old file stays, the folder goes
    podia::io::ForeignFile f(s.root / "m.mp4");
    std::ofstream(f.path(), std::ios::binary) << "half";
  }
  {  // made and removed again by the writer (OpenCV, after a failed header): still told
    podia::io::ForeignFile f(s.root / "m.mp4");
    std::ofstream(f.path(), std::ios::binary) << "";
    fs::remove(f.path());
    EXPECT_TRUE(f.was_created());
  }
  EXPECT_EQ(slurp(s.root / "m.mp4"), "frames");
  EXPECT_EQ(s.names(), (std::set<std::string>{"m.mp4"}));
  // a link planted at the folder's name is refused, not followed; a link as the file, too
  fs::create_directories(s.root / "elsewhere");
  fs::create_directory_symlink(s.root / "elsewhere", s.root / ".n.mp4.podia.tmp.d");
  EXPECT_THROW(podia::io::ForeignFile(s.root / "n.mp4"), IoError);
  EXPECT_TRUE(fs::is_empty(s.root / "elsewhere"));
  {
    podia::io::ForeignFile f(s.root / "k.mp4");
    fs::create_symlink(s.root / "m.mp4", f.path());
    EXPECT_THROW(f.commit(), IoError);
  }
  EXPECT_FALSE(fs::exists(s.root / "k.mp4"));
  EXPECT_EQ(slurp(s.root / "m.mp4"), "frames");
}

}  // namespace
