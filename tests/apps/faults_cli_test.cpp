// Faults injected into `podia` as a child process, and what must hold after each:
//  - a write error (strace: ENOSPC at every write in turn; EIO on write, fsync, fdatasync,
//    rename): exit 1, one line naming the file and the OS error, nothing incomplete in place,
//    no temporary left, and `--resume` then finishes the sweep byte-identical;
//  - a kill (SIGKILL, SIGTERM, SIGINT, injected at a chosen write) during a sweep and during a
//    resume: the checkpoint stays a prefix of the uninterrupted results, and `--resume` (any
//    threads, chunk, ISA) gives byte-identical tables;
//  - two writers into one folder; `--resume` with each class of config change; `reproduce`
//    into a folder it did not make; `simulate` over an earlier run; bad flags checked first;
//  - a read error (strace: EIO on the first read of one file, `-P`) at every kind of input, and
//    special files (FIFO, folder, device) given as inputs: exit 1, one line, nothing written;
//  - an input edited between a sweep and its --resume (refused naming the file); links planted
//    where podia writes (refused, targets untouched); counts over their maximum; movies;
//  - a seeded, bounded fuzz of the sweep TOML, initial_states_file and checkpoint readers.
// Every podia case is small (t_end 4, 12 runs) so the suite stays fast.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/support.hpp"
#include "tests/fuzz_mutate.hpp"

namespace {

namespace fs = std::filesystem;

using podia::test::podia_bin;
using podia::test::run_podia;
using podia::test::slurp;

// A 2 x 2 (mg, F_max) plane, 3 starts a cell: 12 runs, t = 4, in blocks of 2 runs, so the
// checkpoint takes 6 appends. Writes of a fresh sweep, in order: .podia-sweep.json (1), the
// checkpoint's header (2), the six blocks (3-8), cells.csv (9), sweep.json (10).
const std::string sweep_keys =
    "--preset phase-mg-fmax --set 'sweep.mg=[1.0,2.0]' --set 'sweep.fmax=[0.8,1.35]' --set "
    "sweep.initial_states=3 "
    "--set model.t_end=4 --set measure.metric_from=3 --set measure.metric_to=4 --set measure.spectrum_from=2 "
    "--set measure.spectrum_to=4 --set measure.stroke_from=2 --set measure.stroke_to=4 --no-images --quiet";
const std::string tiny = sweep_keys + " --threads 1 --chunk 2";

std::string q(const fs::path& p) {
  std::string s = "'";  // piecewise: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
  s += p.string();
  s += '\'';
  return s;
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> s;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) s.insert(e.path().filename().string());
  return s;
}

/// podia's temporaries and lock: none may survive a command that ended by itself (or by
/// SIGINT/SIGTERM).
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& n : names(dir))
    if (n.find(".podia.tmp") != std::string::npos || n == ".podia.lock") v.push_back(n);
  return v;
}

struct Result {
  int rc;
  std::string out, err;
};

/// Runs `prefix podia args` under a timeout; rc is the exit code, or 128 + the signal.
Result run(const std::string& args, const fs::path& scratch, const std::string& prefix = "") {
  const fs::path out = scratch / "stdout", err = scratch / "stderr";
  const std::string cmd =
      "timeout -k 5 120 " + prefix + " " + q(podia_bin) + " " + args + " >" + q(out) + " 2>" + q(err);
  const int status = std::system(cmd.c_str());
  int rc = -1;
  if (WIFEXITED(status))
    rc = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    rc = 128 + WTERMSIG(status);
  return {rc, slurp(out), slurp(err)};
}

/// strace that fails or signals one system call: `inject` is strace's `-e inject=` value.
/// (LeakSanitizer cannot run under ptrace: a sanitizer build's podia is traced with leak checks
/// off, and every other sanitizer check on.)
std::string strace(const std::string& inject) {
  return "env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 strace -f -qq -o /dev/null -e "
         "trace=" +
         inject.substr(0, inject.find(':')) + " -e inject=" + inject;
}

/// strace that fails one system call on one file only (`-P FILE`: the calls on its fds), its
/// trace in `log`, where the call it failed is marked "(INJECTED)" (see injected()).
std::string strace_on(const fs::path& file, const std::string& inject, const fs::path& log) {
  return "env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 strace -f -qq -o " + q(log) +
         " -P " + q(fs::weakly_canonical(file)) + " -e trace=" + inject.substr(0, inject.find(':')) +
         " -e inject=" + inject;
}
/// Whether the trace shows the fault was injected (a test of a fault that never happened proves nothing).
bool injected(const fs::path& log) { return slurp(log).find("(INJECTED)") != std::string::npos; }

int lines_of(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

/// A fresh scratch folder for one test of this file (tests/apps/support.hpp).
struct Scratch : podia::test::Scratch {
  explicit Scratch(const std::string& name) : podia::test::Scratch("faults", name) {}
};

/// Whether strace is installed (on the PATH) at all.
bool strace_installed() { return std::system("command -v strace >/dev/null 2>&1") == 0; }

/// Whether strace can trace here (it can be installed yet refused ptrace, in a container).
bool strace_works() { return std::system("strace -o /dev/null true >/dev/null 2>&1") == 0; }

/// For a test that injects its fault with strace. Skipped only where strace is truly absent
/// and this is not CI (CI installs it: scripts/deps.sh); installed but not working, or absent
/// on CI, the test fails, so a fault test can never pass by not running.
#define PODIA_NEED_STRACE()                                                                          \
  do {                                                                                               \
    if (!strace_installed()) {                                                                       \
      if (std::getenv("CI") == nullptr) GTEST_SKIP() << "strace is not installed (scripts/deps.sh)"; \
      FAIL() << "strace is not installed, and CI is set: scripts/deps.sh installs it";               \
    }                                                                                                \
    ASSERT_TRUE(strace_works()) << "strace is installed but cannot trace (ptrace not permitted?)";   \
  } while (0)

class Faults : public ::testing::Test {
 protected:
  /// The uninterrupted sweep every interrupted one must equal. Made once per process; a
  /// failure to make it fails each test (in SetUp), never skips it: a fatal failure in
  /// SetUpTestSuite only skips the suite's tests, and ctest would count them passed.
  static void SetUpTestSuite() {
    try {
      ref_ = new Scratch("ref");
      const Result r = run("sweep " + tiny + " --out " + q(ref_->root / "sweep"), ref_->root);
      ref_error_ = r.rc == 0 ? "" : "the reference sweep exited " + std::to_string(r.rc) + ": " + r.err;
    } catch (const std::exception& e) {
      ref_error_ = std::string("the reference sweep could not be made: ") + e.what();
    }
  }
  static void TearDownTestSuite() { delete ref_; }
  void SetUp() override {
    ASSERT_TRUE(ref_ != nullptr && ref_error_.empty()) << ref_error_;
    ASSERT_FALSE(slurp(ref("results.csv")).empty()) << "the reference sweep wrote no results";
  }
  static fs::path ref(const char* file) { return ref_->root / "sweep" / file; }

  /// The folder holds exactly the finished sweep, equal to the reference.
  static void expect_whole_sweep(const fs::path& dir) {
    EXPECT_EQ(slurp(dir / "results.csv"), slurp(ref("results.csv"))) << dir;
    EXPECT_EQ(slurp(dir / "cells.csv"), slurp(ref("cells.csv"))) << dir;
    EXPECT_EQ(names(dir),
              (std::set<std::string>{".podia-sweep.json", "cells.csv", "results.csv", "sweep.json"}))
        << dir;
  }
  /// `partial` is a prefix of the reference results (whole rows, perhaps one cut).
  static void expect_prefix(const fs::path& partial) {
    const std::string p = slurp(partial), whole = slurp(ref("results.csv"));
    EXPECT_GT(p.size(), 0u);
    EXPECT_LT(p.size(), whole.size());
    EXPECT_EQ(whole.compare(0, p.size(), p), 0) << "the checkpoint is not a prefix of the results";
  }
  static Scratch* ref_;
  static std::string ref_error_;
};
Scratch* Faults::ref_ = nullptr;
std::string Faults::ref_error_;

// ---- write errors ---------------------------------------------------------------------------

TEST_F(Faults, SweepEnospcAtEveryWriteExitsOneNamesTheFileAndResumesWhole) {
  PODIA_NEED_STRACE();
  Scratch s("enospc");
  int failed = 0;
  bool finished = false;
  for (int n = 1; n <= 30 && !finished; ++n) {
    const fs::path dir = s.root / std::to_string(n);
    const Result r = run("sweep " + tiny + " --out " + q(dir), s.root,
                         strace("write:error=ENOSPC:when=" + std::to_string(n)));
    if (r.rc == 0) {  // n is past the last write
      finished = true;
      expect_whole_sweep(dir);
      continue;
    }
    ++failed;
    EXPECT_EQ(r.rc, 1) << "write " << n << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir.string() + "/"), std::string::npos) << "names the file: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "results.csv")) << "write " << n << ": incomplete results in place";
    EXPECT_TRUE(leftovers(dir).empty()) << "write " << n << ": " << leftovers(dir)[0];
    // the disk has room again: the same sweep, resumed, is the uninterrupted one
    const Result again = run("sweep " + tiny + " --resume --out " + q(dir), s.root);
    EXPECT_EQ(again.rc, 0) << "write " << n << ": " << again.err;
    expect_whole_sweep(dir);
  }
  EXPECT_TRUE(finished);
  EXPECT_EQ(failed, 10) << "a fresh sweep of 6 blocks makes 10 writes";
}

TEST_F(Faults, SweepEioOnWriteFsyncFdatasyncAndRenameIsExitOne) {
  PODIA_NEED_STRACE();
  Scratch s("eio");
  // write 4: a checkpoint block; fsync 1: the identity file; fsync 3: the new checkpoint;
  // fdatasync 1: the checkpoint's close; rename 1, 2: identity and checkpoint into place;
  // rename 5: the checkpoint becoming results.csv, the very last step
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"write:error=EIO:when=4", "Input/output error"},
      {"fsync:error=EIO:when=1", "Input/output error"},
      {"fsync:error=EIO:when=3", "Input/output error"},
      {"fdatasync:error=EIO:when=1", "Input/output error"},
      {"rename:error=EIO:when=1", "Input/output error"},
      {"rename:error=EACCES:when=2", "Permission denied"},
      {"rename:error=EXDEV:when=5", "Invalid cross-device link"}};
  int k = 0;
  for (const auto& [inject, message] : cases) {
    const fs::path dir = s.root / std::to_string(k++);
    const Result r = run("sweep " + tiny + " --out " + q(dir), s.root, strace(inject));
    EXPECT_EQ(r.rc, 1) << inject << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << inject << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "results.csv")) << inject;
    EXPECT_TRUE(leftovers(dir).empty()) << inject << ": " << leftovers(dir)[0];
  }
}

TEST_F(Faults, SimulateEnospcAtEveryWriteLeavesNoTemporaryAndNoHalfRun) {
  PODIA_NEED_STRACE();
  Scratch s("sim_enospc");
  const std::set<std::string> all = {
    "trajectory.csv",
    "events.csv",
    "run.json"
#if PODIA_HAVE_RENDER
    ,
    "run.png"
#endif
  };
  bool finished = false;
  int failed = 0;
  for (int n = 1; n <= 12 && !finished; ++n) {
    const fs::path dir = s.root / std::to_string(n);
    const Result r = run("simulate --preset walker2 --set t_end=2 --out " + q(dir), s.root,
                         strace("write:error=ENOSPC:when=" + std::to_string(n)));
    if (r.rc == 0) {
      finished = true;
      EXPECT_EQ(names(dir), all);
      continue;
    }
    ++failed;
    EXPECT_EQ(r.rc, 1) << "write " << n << ": " << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_TRUE(leftovers(dir).empty()) << "write " << n << ": " << leftovers(dir)[0];
    if (r.err.find("standard output") ==
        std::string::npos) {  // else the files were all written, the summary line not
      EXPECT_NE(names(dir), all) << "write " << n << " failed, yet every file is there";
    }
  }
  EXPECT_TRUE(finished);
  EXPECT_GE(failed, 4) << "trajectory, events, run.json (and run.png) are each a write, then stdout";
}

#if PODIA_HAVE_RENDER
TEST_F(Faults, RenderEnospcAtEveryWriteLeavesNoTemporaryImage) {
  PODIA_NEED_STRACE();
  Scratch s("render_enospc");
  const fs::path dir = s.root / "sweep";
  ASSERT_EQ(run("sweep " + tiny + " --out " + q(dir), s.root).rc, 0);
  bool finished = false;
  int failed = 0;
  for (int n = 1; n <= 10 && !finished; ++n) {
    for (const char* img : {"phase_p.png", "phase_bounce.png", "cost_locomotion.png", "cost_transport.png",
                            "phase_gait.png", "phase_fail.png"})
      fs::remove(dir / img);
    const Result r = run("render " + q(dir), s.root, strace("write:error=ENOSPC:when=" + std::to_string(n)));
    if (r.rc == 0) {
      finished = true;
      EXPECT_TRUE(fs::exists(dir / "phase_fail.png"));       // the last map drawn
      EXPECT_FALSE(fs::exists(dir / "cost_transport.png"));  // the same map x 20: not drawn
      continue;
    }
    ++failed;
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_TRUE(r.err.find(".png") != std::string::npos || r.err.find("standard output") != std::string::npos)
        << "names the image (or the list of them printed): " << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_TRUE(leftovers(dir).empty()) << "write " << n << ": " << leftovers(dir)[0];
  }
  EXPECT_TRUE(finished);
  // the fault happened: each of render's writes failed in turn before the run that finished
  // (an injection that missed would finish at n = 1): phase_p.png, phase_bounce.png,
  // cost_locomotion.png, phase_gait.png, phase_fail.png, then the list of them on standard output
  EXPECT_EQ(failed, 6) << "render makes 6 writes, and each must have failed once";
}
#endif

TEST_F(Faults, EveryFileIsSyncedBeforeItIsRenamedIntoPlaceAndItsFolderAfter) {
  // Durability cannot be seen without a power cut, so the order of the calls is checked: each
  // file renamed into place was fsync'ed (or fdatasync'ed) first, and its folder is fsync'ed
  // after the rename, before the next one. (A dropped fsync otherwise passes every test.)
  PODIA_NEED_STRACE();
  Scratch s("sync_order");
  const fs::path dir = s.root / "out", log = s.root / "calls";
  const Result r = run("sweep " + tiny + " --out " + q(dir), s.root,
                       "env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 strace -f -qq -y -e "
                       "trace=fsync,fdatasync,rename -o " +
                           q(log));
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::regex sync_call(R"re((fsync|fdatasync)\(\d+<([^>]*)>\) += 0)re"),
      rename_call(R"re(rename\("([^"]*)", "([^"]*)"\) += 0)re");
  std::set<std::string> synced;
  std::string folder_due;  // the folder a rename made due for an fsync
  int renames = 0;
  std::istringstream in(slurp(log));
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (std::regex_search(l, m, sync_call)) {
      synced.insert(m[2]);
      if (m[2] == folder_due) folder_due.clear();
    } else if (std::regex_search(l, m, rename_call)) {
      EXPECT_TRUE(folder_due.empty()) << "no fsync of " << folder_due << " before: " << l;
      EXPECT_EQ(synced.count(m[1]), 1u) << "renamed before it was synced: " << l;
      folder_due = fs::path(m[2].str()).parent_path().string();
      ++renames;
    }
  }
  EXPECT_TRUE(folder_due.empty()) << "no fsync of " << folder_due << " after the last rename";
  EXPECT_EQ(renames, 5) << "identity, checkpoint, cells.csv, sweep.json, results.csv";
}

// ---- kills ------------------------------------------------------------------------------------

TEST_F(Faults, KilledSweepResumesByteIdenticalWithOtherThreadsChunkAndIsa) {
  PODIA_NEED_STRACE();
  Scratch s("kill");
  for (const auto& [sig, num] :
       std::vector<std::pair<std::string, int>>{{"KILL", 9}, {"TERM", 15}, {"INT", 2}}) {
    const fs::path dir = s.root / sig;
    // the signal arrives as the 5th write starts: the header and two blocks are out
    const Result r =
        run("sweep " + tiny + " --out " + q(dir), s.root, strace("write:signal=" + sig + ":when=5"));
    EXPECT_EQ(r.rc, 128 + num) << sig << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "results.csv"));
    expect_prefix(dir / ".results.csv.partial");
    if (sig != "KILL") {
      EXPECT_TRUE(leftovers(dir).empty()) << sig << " left " << leftovers(dir)[0];
    }
    const Result again =
        run("sweep " + sweep_keys + " --threads 2 --chunk 5 --isa scalar --resume --out " + q(dir), s.root);
    ASSERT_EQ(again.rc, 0) << again.err;
    expect_whole_sweep(dir);
    // KILL stops the 5th write; TERM and INT let it finish, then the handler runs
    EXPECT_EQ(nlohmann::json::parse(slurp(dir / "sweep.json"))["resumed_runs"], sig == "KILL" ? 4 : 6) << sig;
  }
}

TEST_F(Faults, KillsDuringAResumeNeverDamageTheCheckpoint) {
  PODIA_NEED_STRACE();
  Scratch s("kill_resume");
  const fs::path dir = s.root / "out", partial = dir / ".results.csv.partial";
  ASSERT_EQ(run("sweep " + tiny + " --out " + q(dir), s.root, strace("write:signal=KILL:when=5")).rc, 137);
  const std::string kept = slurp(partial);
  // killed while writing the resumed checkpoint (its first write): the old one is untouched
  EXPECT_EQ(run("sweep " + tiny + " --resume --out " + q(dir), s.root, strace("write:signal=KILL:when=1")).rc,
            137);
  EXPECT_EQ(slurp(partial), kept);
  // terminated after two more blocks: a longer prefix, and no temporary
  EXPECT_EQ(run("sweep " + tiny + " --resume --out " + q(dir), s.root, strace("write:signal=TERM:when=3")).rc,
            143);
  expect_prefix(partial);
  EXPECT_GT(slurp(partial).size(), kept.size());
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir)[0];
  ASSERT_EQ(run("sweep " + tiny + " --resume --out " + q(dir), s.root).rc, 0);
  expect_whole_sweep(dir);
}

TEST_F(Faults, WhatAKillMinusNineLeftIsCleanedByTheNextRun) {
  PODIA_NEED_STRACE();
  Scratch s("stale");
  const fs::path dir = s.root / "out";
  // killed while writing the identity file: its temporary and the lock file stay behind
  EXPECT_EQ(run("sweep " + tiny + " --out " + q(dir), s.root, strace("write:signal=KILL:when=1")).rc, 137);
  EXPECT_EQ(names(dir), (std::set<std::string>{".podia-sweep.json.podia.tmp", ".podia.lock"}));
  const Result r = run("sweep " + tiny + " --out " + q(dir), s.root);
  ASSERT_EQ(r.rc, 0) << r.err;
  expect_whole_sweep(dir);
}

// ---- one writer per folder ---------------------------------------------------------------------

TEST_F(Faults, AFolderAnotherPodiaHoldsIsRefusedAtOnce) {
  Scratch s("locked");
  const fs::path dir = s.root / "out";
  fs::create_directories(dir);
  const int fd =
      ::open((dir / ".podia.lock").c_str(), O_RDWR | O_CREAT, 0644);  // as a running podia holds it
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  for (const std::string& cmd : {"sweep " + tiny, "sweep " + tiny + " --resume",
                                 std::string("simulate --preset walker2 --set t_end=2 --no-images"),
                                 std::string("reproduce --quick")}) {
    const Result r = run(cmd + " --out " + q(dir), s.root);
    EXPECT_EQ(r.rc, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("another podia"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir.string()), std::string::npos) << "names the folder: " << r.err;
    EXPECT_EQ(names(dir), (std::set<std::string>{".podia.lock"})) << cmd << " wrote into a held folder";
  }
  const Result r = run("render " + q(dir), s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("another podia"), std::string::npos) << r.err;
  ::close(fd);
}

TEST_F(Faults, TwoSweepsIntoOneFolderOneRunsTheOtherIsRefused) {
  PODIA_NEED_STRACE();
  Scratch s("two");
  const fs::path dir = s.root / "out";
  // the first is slowed (every write waits 0.3 s) so the second starts while it runs
  const std::string first =
      "env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 timeout 120 strace -f -qq -o /dev/null "
      "-e "
      "trace=write -e inject=write:delay_enter=300000 " +
      q(podia_bin) + " sweep " + tiny + " --out " + q(dir) + " 2>" + q(s.root / "err1");
  const std::string script = "(" + first + "; echo $? >" + q(s.root / "rc1") + ") & " +
                             "for i in $(seq 400); do [ -f " + q(dir / ".results.csv.partial") +
                             " ] && break; sleep 0.02; done; " + "timeout 60 " + q(podia_bin) + " sweep " +
                             tiny + " --resume --out " + q(dir) + " 2>" + q(s.root / "err2") + "; echo $? >" +
                             q(s.root / "rc2") + "; wait";
  ASSERT_EQ(std::system(("bash -c " + q(script)).c_str()), 0);
  EXPECT_EQ(slurp(s.root / "rc2"), "2\n") << slurp(s.root / "err2");
  EXPECT_NE(slurp(s.root / "err2").find("another podia"), std::string::npos) << slurp(s.root / "err2");
  EXPECT_EQ(slurp(s.root / "rc1"), "0\n") << slurp(s.root / "err1");
  expect_whole_sweep(dir);
}

// ---- --resume checks what the sweep is ------------------------------------------------------------

struct Change {
  const char* name;
  std::string args;  // replacing or added to the sweep's own
  const char* key;   // what the refusal must name
};

class ResumeChange : public Faults, public ::testing::WithParamInterface<Change> {};

TEST_P(ResumeChange, IsRefusedNamingTheKeyAndKeepsTheCheckpoint) {
  // an interrupted sweep, made by hand (no strace needed): the reference's identity and the
  // first 40% of its results, the last row cut in half
  Scratch s(std::string("change_") + GetParam().name);
  const fs::path dir = s.root / "out", partial = dir / ".results.csv.partial";
  fs::create_directories(dir);
  fs::copy_file(ref(".podia-sweep.json"), dir / ".podia-sweep.json");
  const std::string whole = slurp(ref("results.csv"));
  spit(partial, whole.substr(0, whole.size() * 2 / 5));
  const std::string kept = slurp(partial);
  const Result r = run("sweep " + tiny + " " + GetParam().args + " --resume --out " + q(dir), s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(lines_of(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().key), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("was "), std::string::npos) << "gives the old value: " << r.err;
  EXPECT_EQ(slurp(partial), kept);
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
}

INSTANTIATE_TEST_SUITE_P(
    EveryClass, ResumeChange,
    ::testing::Values(Change{"t_end", "--set model.t_end=5", "model.t_end"},
                      Change{"axis_range", "--set 'sweep.mg=[1.0,2.5]'", "sweep.mg"},
                      Change{"axis_values", "--set 'sweep.fmax=[0.8,1.35,2.0]'", "sweep.fmax"},
                      Change{"initial_states", "--set sweep.initial_states=4", "sweep.initial_states"},
                      Change{"gamma", "--set model.gamma=40", "model.gamma"},
                      Change{"seed", "--set model.seed=3", "model.seed"},
                      Change{"precision", "--precision float", "--precision"},
                      Change{"rule", "--set rule.stall_speed=0.1", "rule.stall_speed"},
                      Change{"window", "--set measure.metric_from=2", "measure.metric_from"},
                      Change{"events", "--set 'model.events=\"step-end\"'", "model.events"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_F(Faults, ResumeWithEditedInitialStatesFileIsRefused) {
  PODIA_NEED_STRACE();
  Scratch s("states_file");
  const fs::path dir = s.root / "out", csv = s.root / "states.csv";
  const std::string rows =
      "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9\n"
      "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4\n0.3,0.2,0.1,0,-0.1,-0.2,-0.3,0.4,0.5,0.1\n";
  spit(csv, rows);
  const std::string args =
      "sweep " + tiny + " --set 'sweep.initial_states_file=\"" + csv.string() + "\"' --out " + q(dir);
  ASSERT_EQ(run(args, s.root, strace("write:signal=KILL:when=4")).rc, 137);
  std::string edited = rows;
  edited[edited.find("0.5,-0.1") + 2] = '0';  // 0.5 -> 0.0 in one state
  spit(csv, edited);
  const Result r = run(args + " --resume", s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("initial_states_file"), std::string::npos) << r.err;
  spit(csv, rows);
  const Result ok = run(args + " --resume", s.root);
  EXPECT_EQ(ok.rc, 0) << ok.err;
}

TEST_F(Faults, ACheckpointWithoutIdentityIsNotResumed) {
  Scratch s("no_identity");
  const fs::path dir = s.root / "out";
  fs::create_directories(dir);
  const std::string whole = slurp(ref("results.csv"));
  spit(dir / ".results.csv.partial", whole.substr(0, whole.size() / 2));
  const Result r = run("sweep " + tiny + " --resume --out " + q(dir), s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(".podia-sweep.json"), std::string::npos) << r.err;
}

// ---- folders are never deleted -------------------------------------------------------------------

TEST_F(Faults, ReproduceRefusesAFolderItDidNotMake) {
  Scratch s("reproduce_foreign");
  const fs::path dir = s.root / "mine";
  fs::create_directories(dir / "phase-mg-fmax");
  spit(dir / "phase-mg-fmax" / "notes.txt", "my own notes\n");
  const Result r = run("reproduce --quick --out " + q(dir), s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;
  EXPECT_EQ(names(dir), (std::set<std::string>{"phase-mg-fmax"}));
  EXPECT_EQ(slurp(dir / "phase-mg-fmax" / "notes.txt"), "my own notes\n");
}

TEST_F(Faults, SimulateReplacesEveryFileOfAnEarlierRun) {
  Scratch s("sim_stale");
  const fs::path dir = s.root / "run";
  ASSERT_EQ(run("simulate --preset walker2 --set t_end=3 --out " + q(dir), s.root).rc, 0);
  const std::string before = slurp(dir / "trajectory.csv");
#if PODIA_HAVE_RENDER
  ASSERT_TRUE(fs::exists(dir / "run.png"));
#endif
  spit(dir / "run.mp4", "a movie of the earlier run");
  ASSERT_EQ(run("simulate --preset walker2 --set t_end=2 --no-images --out " + q(dir), s.root).rc, 0);
  EXPECT_EQ(names(dir), (std::set<std::string>{"trajectory.csv", "events.csv", "run.json"}))
      << "stale run.png/run.mp4";
  EXPECT_NE(slurp(dir / "trajectory.csv"), before);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "run.json"))["parameters"]["t_end"], 2.0);
}

TEST_F(Faults, ARunFolderAndASweepFolderAreNeverMixed) {
  Scratch s("kinds");
  const fs::path run_dir = s.root / "run";
  ASSERT_EQ(run("simulate --preset walker2 --set t_end=2 --no-images --out " + q(run_dir), s.root).rc, 0);
  Result r = run("sweep " + tiny + " --out " + q(run_dir), s.root);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("simulate run"), std::string::npos) << r.err;
  r = run("simulate --preset walker2 --set t_end=2 --out " + q(ref_->root / "sweep"), s.root);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("holds a podia sweep"), std::string::npos) << r.err;
  expect_whole_sweep(ref_->root / "sweep");
}

// ---- the run's verdict --------------------------------------------------------------------------

TEST_F(Faults, SimulateGivesTheVerdictAOneRunSweepGives) {
  Scratch s("verdict");
  for (const std::string fmax : {"0.2", "1.0"}) {  // a stall (it goes nowhere), and a crawl
    const fs::path run_dir = s.root / ("run" + fmax), sweep_dir = s.root / ("sweep" + fmax);
    const Result r =
        run("simulate --preset crawl --set t_end=5 --set fmax=" + fmax + " --no-images --out " + q(run_dir),
            s.root);
    ASSERT_EQ(r.rc, 0) << r.err;
    spit(s.root / "one.toml",
         "[model]\npreset = \"crawl\"\nt_end = 5\nfmax = " + fmax + "\n");  // a one-run sweep
    const Result sw =
        run("sweep " + q(s.root / "one.toml") + " --no-images --quiet --out " + q(sweep_dir), s.root);
    ASSERT_EQ(sw.rc, 0) << sw.err;
    std::istringstream rows(slurp(sweep_dir / "results.csv"));
    std::string header, row;
    std::getline(rows, header);
    std::getline(rows, row);
    std::vector<std::string> h, c;
    for (std::stringstream a(header); std::getline(a, row, ',');) h.push_back(row);
    std::getline(std::istringstream(slurp(sweep_dir / "results.csv")).ignore(1 << 20, '\n'), row);
    for (std::stringstream a(row); std::getline(a, header, ',');) c.push_back(header);
    auto col = [&](const char* name) {
      return c[std::size_t(std::find(h.begin(), h.end(), name) - h.begin())];
    };
    const auto st = nlohmann::json::parse(slurp(run_dir / "run.json"))["status"];
    EXPECT_EQ(st["status"], col("status"));
    EXPECT_EQ(st["failure"], col("failure"));
    EXPECT_EQ(st["gait"], col("gait"));
    if (col("status") == "failed") {
      EXPECT_EQ(st["failure_time"].get<double>(), std::stod(col("failure_time")));
      EXPECT_NE(r.out.find("failed: " + col("failure")), std::string::npos) << r.out;
    } else {
      EXPECT_NE(r.out.find("ok: " + col("gait")), std::string::npos) << r.out;
    }
    if (fmax == "0.2") {
      EXPECT_EQ(col("failure"), "stall") << "F_max = 0.2 must go nowhere";
    }
  }
}

// ---- checked before any work ----------------------------------------------------------------------

TEST_F(Faults, BadOutThreadsAndHugeRunsAreRefusedFirstNamingTheFlag) {
  Scratch s("first");
  spit(s.root / "afile", "x");
  struct Bad {
    std::string args, names;
  };
  const std::vector<Bad> bad = {
      {"sweep " + sweep_keys + " --out " + q(s.root / "afile"), "--out"},
      {"sweep " + sweep_keys + " --out " + q(s.root / "afile" / "sub"), "--out"},
      {"simulate --preset walker2 --out " + q(s.root / "afile"), "--out"},
      {"reproduce --quick --out " + q(s.root / "afile"), "--out"},
      {"sweep " + sweep_keys + " --threads 0 --out " + q(s.root / "o"), "--threads"},
      {"sweep " + sweep_keys + " --threads -1 --out " + q(s.root / "o"), "--threads"},
      {"reproduce --quick --threads 0 --out " + q(s.root / "o"), "--threads"},
      {"simulate --preset walker2 --set t_end=1e9 --out " + q(s.root / "o"), "--allow-large"},
      {"sweep --preset phase-mg-fmax --set model.t_end=1e7 --out " + q(s.root / "o"), "--allow-large"}};
  for (const auto& b : bad) {
    const Result r = run(b.args, s.root);
    EXPECT_EQ(r.rc, 2) << b.args << ": " << r.err;
    EXPECT_NE(r.err.find(b.names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(s.root / "o")) << b.args << " wrote something";
  }
  // the cap is lifted by the flag it names (a dry run checks without running)
  const Result r = run(
      "sweep --preset phase-mg-fmax --set model.t_end=1e7 --allow-large --dry-run --out " + q(s.root / "o"),
      s.root);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_FALSE(fs::exists(s.root / "o"));
}

// ---- every read is checked ------------------------------------------------------------------------

const std::string states_rows =
    "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9\n"
    "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4\n0.3,0.2,0.1,0,-0.1,-0.2,-0.3,0.4,0.5,0.1\n";
const std::string profile_rows = "x,y\n-100,0\n0,0.05\n100,0\n";

TEST_F(Faults, AReadErrorAtEveryKindOfInputIsExitOneBeforeAnyWork) {
  Scratch s("read_eio");
  const fs::path sweep_toml = s.root / "sweep.toml", sim_toml = s.root / "sim.toml",
                 states = s.root / "states.csv", ground = s.root / "ground.csv";
  spit(sweep_toml, "[model]\npreset = \"crawl\"\nt_end = 2\n[sweep]\nfmax = [0.8, 1.2]\n");
  spit(sim_toml, "preset = \"walker2\"\nt_end = 2\n");
  spit(states, states_rows);
  spit(ground, profile_rows);
  struct Input {
    const char* kind;
    fs::path file;
    std::string args;        // before --out
    const char* when = "1";  // which read of the file fails
  };
  const std::string with_states =
      "sweep " + tiny + " --set 'sweep.initial_states_file=\"" + states.string() + "\"'";
  const std::vector<Input> inputs = {
      {"sweep config", sweep_toml, "sweep " + q(sweep_toml) + " --quiet --no-images"},
      {"simulate config", sim_toml, "simulate --config " + q(sim_toml) + " --no-images"},
      {"initial_states_file", states, with_states},
      // the read after the whole file came in, which would have said "the end": still an error
      {"initial_states_file, its second read", states, with_states, "2"},
      {"profile_file", ground,
       "sweep " + tiny + " --set 'model.terrain=\"profile\"' --set 'model.profile_file=\"" + ground.string() +
           "\"'"},
      {"simulate profile_file", ground,
       "simulate --preset walker2 --set t_end=2 --no-images --set 'terrain=\"profile\"' --set "
       "'profile_file=\"" +
           ground.string() + "\"'"}};
  for (const auto& in : inputs) {
    const fs::path dir = s.root / "out", log = s.root / "trace";
    const Result r = run(in.args + " --out " + q(dir), s.root,
                         strace_on(in.file, std::string("read:error=EIO:when=") + in.when, log));
    EXPECT_TRUE(injected(log)) << in.kind << ": no read of " << in.file << " was failed";
    EXPECT_EQ(r.rc, 1) << in.kind << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("podia: error: " + in.file.string() + ": cannot read"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Input/output error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << in.kind << ": wrote " << dir;
    fs::remove_all(dir);
  }
}

TEST_F(Faults, AnInterruptedReadIsRetriedNotAnError) {
  Scratch s("read_eintr");
  const fs::path toml = s.root / "sweep.toml", log = s.root / "trace";
  spit(toml, "[model]\npreset = \"crawl\"\nt_end = 2\n[sweep]\nfmax = [0.8, 1.2]\n");
  const Result r =
      run("sweep " + q(toml) + " --dry-run", s.root, strace_on(toml, "read:error=EINTR:when=1", log));
  EXPECT_TRUE(injected(log));
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("2 runs"), std::string::npos) << "the config's sweep, not the defaults: " << r.out;
}

TEST_F(Faults, AReadErrorOnResumeOrRenderKeepsEveryFile) {
  Scratch s("read_eio_resume");
  const fs::path dir = s.root / "out", partial = dir / ".results.csv.partial", log = s.root / "trace";
  ASSERT_EQ(run("sweep " + tiny + " --out " + q(dir), s.root, strace("write:signal=KILL:when=5")).rc, 137);
  const std::string kept = slurp(partial);
  for (const fs::path& file : {dir / ".podia-sweep.json", partial}) {
    const Result r = run("sweep " + tiny + " --resume --out " + q(dir), s.root,
                         strace_on(file, "read:error=EIO:when=1", log));
    EXPECT_TRUE(injected(log)) << file;
    EXPECT_EQ(r.rc, 1) << file << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(file.string() + ": cannot read"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Input/output error"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(partial), kept) << "a failed read must not shorten the checkpoint";
    EXPECT_FALSE(fs::exists(dir / "results.csv"));
  }
#if PODIA_HAVE_RENDER
  // render reads results.csv, cells.csv and sweep.json; a failed read draws nothing
  const fs::path done = s.root / "done";
  ASSERT_EQ(run("sweep " + tiny + " --out " + q(done), s.root).rc, 0);
  for (const char* file : {"results.csv", "cells.csv", "sweep.json"}) {
    const Result r = run("render " + q(done), s.root, strace_on(done / file, "read:error=EIO:when=1", log));
    EXPECT_TRUE(injected(log)) << file;
    EXPECT_EQ(r.rc, 1) << file << ": " << r.err;
    EXPECT_NE(r.err.find((done / file).string() + ": cannot read"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(done / "phase_p.png")) << file;
  }
#endif
}

TEST_F(Faults, SpecialFilesGivenAsInputsAreRefusedByKindAndNothingHangs) {
  Scratch s("special");
  const fs::path fifo = s.root / "fifo", folder = s.root / "folder";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);  // a read would wait for a writer forever
  fs::create_directories(folder);
  const auto states = [&](const fs::path& p) {
    return "sweep " + tiny + " --set 'sweep.initial_states_file=\"" + p.string() + "\"' --dry-run";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweep " + q(fifo) + " --dry-run", "the config is a FIFO"},
      {"simulate --config " + q(fifo) + " --out " + q(s.root / "o"), "the config is a FIFO"},
      {states(fifo), "sweep.initial_states_file is a FIFO"},
      {states(folder), "sweep.initial_states_file is a folder"},
      {states("/dev/zero"), "sweep.initial_states_file is a character device"},
      {"simulate --preset walker2 --set 'terrain=\"profile\"' --set 'profile_file=\"/dev/zero\"' --out " +
           q(s.root / "o"),
       "profile_file is a character device"}};
  for (const auto& [args, says] : cases) {
    const Result r = run(args, s.root);
    EXPECT_EQ(r.rc, 1) << args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(s.root / "o"));
  }
#if PODIA_HAVE_RENDER
  // a results.csv that is a link to /dev/zero is refused, not read until memory runs out
  const fs::path dir = s.root / "sweep";
  ASSERT_EQ(run("sweep " + tiny + " --out " + q(dir), s.root).rc, 0);
  fs::remove(dir / "results.csv");
  fs::create_symlink("/dev/zero", dir / "results.csv");
  const Result r = run("render " + q(dir), s.root);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("results.csv: the table is a character device"), std::string::npos) << r.err;
#endif
}

// ---- inputs by content ---------------------------------------------------------------------------

TEST_F(Faults, ResumeAfterEditingTheProfileOrTheConfigFileIsRefusedNamingIt) {
  Scratch s("edited_inputs");
  const fs::path ground = s.root / "ground.csv", dir = s.root / "out";
  spit(ground, profile_rows);
  const std::string args = "sweep " + tiny +
                           " --set 'model.terrain=\"profile\"' --set 'model.profile_file=\"" +
                           ground.string() + "\"' --out " + q(dir);
  ASSERT_EQ(run(args, s.root, strace("write:signal=KILL:when=5")).rc, 137);
  spit(ground, "x,y\n-100,0\n0,0.06\n100,0\n");  // the same path, another ground
  Result r = run(args + " --resume", s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(lines_of(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("model.profile_file '" + ground.string() + "': its content changed"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
  spit(ground, profile_rows);  // back as it was: the sweep goes on
  r = run(args + " --resume", s.root);
  EXPECT_EQ(r.rc, 0) << r.err;
  // a config file: a comment changes no key, yet the file is not the one the sweep began with
  const fs::path toml = s.root / "sweep.toml", dir2 = s.root / "out2";
  const std::string text =
      "[model]\npreset = \"crawl\"\nt_end = 4\n[sweep]\nfmax = [0.8, 1.2]\ninitial_states = 3\n"
      "[measure]\nmetric_from = 3\nmetric_to = 4\nspectrum_from = 2\nspectrum_to = 4\nstroke_from = 2\n"
      "stroke_to = 4\n";
  spit(toml, text);
  const std::string cfg = "sweep " + q(toml) + " --quiet --no-images --threads 1 --chunk 2 --out " + q(dir2);
  ASSERT_EQ(run(cfg, s.root, strace("write:signal=KILL:when=4")).rc, 137);
  spit(toml, text + "# edited\n");
  r = run(cfg + " --resume", s.root);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("config '" + toml.string() + "': its content changed"), std::string::npos) << r.err;
  spit(toml, text);
  r = run(cfg + " --resume", s.root);
  EXPECT_EQ(r.rc, 0) << r.err;
}

// ---- podia writes only what it made --------------------------------------------------------------

TEST_F(Faults, LinksWherePodiaWritesAreRefusedAndTheirTargetsUntouched) {
  Scratch s("links");
  const fs::path target = s.root / "target";
  spit(target, "precious\n");
  auto plant = [&](const fs::path& link) {
    fs::create_directories(link.parent_path());
    fs::create_symlink(target, link);
  };
  struct Case {
    std::string args;
    fs::path link;
  };
  const std::vector<Case> cases = {
      {"sweep " + tiny + " --out " + q(s.root / "a"), s.root / "a" / "cells.csv"},
      {"sweep " + tiny + " --out " + q(s.root / "b"), s.root / "b" / ".podia.lock"},
      {"simulate --preset walker2 --set t_end=2 --no-images --out " + q(s.root / "c"),
       s.root / "c" / "events.csv"}};
  for (const auto& c : cases) {
    plant(c.link);
    const Result r = run(c.args, s.root);
    EXPECT_EQ(r.rc, 1) << c.args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.link.string()), std::string::npos) << "names the link: " << r.err;
    EXPECT_EQ(slurp(target), "precious\n") << c.link;
    EXPECT_TRUE(fs::is_symlink(c.link)) << c.link << " was replaced";
    EXPECT_FALSE(fs::exists(c.link.parent_path() / "results.csv"));
  }
  // a link to a folder elsewhere, where a report puts one of its runs
  const fs::path report = s.root / "report", elsewhere = s.root / "elsewhere";
  fs::create_directories(report);
  fs::create_directories(elsewhere);
  spit(report / ".podia-reproduce", "podia reproduce writes here\n");
  fs::create_directory_symlink(elsewhere, report / "runs");
  const Result r = run("reproduce --quick --out " + q(report), s.root);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find((report / "runs").string() + ": is a symbolic link"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(elsewhere)) << "wrote through the link";
}

TEST_F(Faults, ALinkPlantedAtATemporarysNameDuringARunIsNeverWrittenThrough) {
  Scratch s("link_tmp");
  const fs::path dir = s.root / "out", target = s.root / "target";
  spit(target, "precious\n");
  // the sweep is slowed (every write waits 0.3 s); once its checkpoint is there, a link is
  // planted where cells.csv's temporary will be made (after the stale ones were removed)
  const std::string slow =
      "env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 timeout 120 strace -f -qq -o /dev/null "
      "-e trace=write -e inject=write:delay_enter=300000 " +
      q(podia_bin) + " sweep " + tiny + " --out " + q(dir) + " 2>" + q(s.root / "err");
  const std::string script = "(" + slow + "; echo $? >" + q(s.root / "rc") + ") & " +
                             "for i in $(seq 400); do [ -f " + q(dir / ".results.csv.partial") +
                             " ] && break; sleep 0.02; done; ln -s " + q(target) + " " +
                             q(dir / ".cells.csv.podia.tmp") + "; wait";
  ASSERT_EQ(std::system(("bash -c " + q(script)).c_str()), 0);
  EXPECT_EQ(slurp(s.root / "rc"), "1\n") << slurp(s.root / "err");
  EXPECT_NE(
      slurp(s.root / "err").find("cells.csv: cannot create its temporary .cells.csv.podia.tmp: File exists"),
      std::string::npos)
      << slurp(s.root / "err");
  EXPECT_EQ(slurp(target), "precious\n") << "written through the planted link";
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
}

// ---- no crash on any number ----------------------------------------------------------------------

TEST_F(Faults, CountsOverTheirMaximumAndSweepsOverMemoryAreRefusedFirst) {
  Scratch s("counts");
  const fs::path o = s.root / "o";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"sweep " + tiny + " --threads 65537", "--threads"},
      {"sweep " + sweep_keys + " --threads 2147483647", "--threads"},
      {"sweep " + sweep_keys + " --threads 99999999999999999999", "--threads"},
      {"sweep " + sweep_keys + " --chunk 1048577", "--chunk"},
      {"boundary --preset boundary-fmax --threads 65537", "--threads"},
      {"reproduce --quick --threads 65537", "--threads"},
      // 10^9 runs: --allow-large lifts the caps, not the machine's memory
      {"sweep " + sweep_keys +
           " --set 'sweep.mg={from=0.5,to=3,steps=31623}' --set 'sweep.fmax={from=0.5,to=3,steps=31623}' "
           "--set sweep.initial_states=1 --allow-large",
       "memory"}};
  for (const auto& [args, names] : bad) {
    const Result r = run(args + " --out " + q(o), s.root);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(o)) << args << " wrote something";
  }
  const Result ok = run("sweep " + sweep_keys + " --threads 1024 --dry-run", s.root);  // the maximum itself
  EXPECT_EQ(ok.rc, 0) << ok.err;
}

// ---- one line for every error --------------------------------------------------------------------

TEST_F(Faults, ParseErrorsAndBadValuesAreOneEscapedLine) {
  Scratch s("one_line");
  spit(s.root / "states.csv", "theta_0\x1b[2J,theta_1\nnot,\x01numbers\n");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"sweep " + tiny + " --bogus --dry-run", "--bogus"},
      {"sweep " + tiny + " --threads --dry-run", "--threads"},
      {"simulate --preset walker2", "--out"},
      {"sweep " + tiny + " --set \"$(printf 'model.t_end=4\\nmodel.seed=3')\" --dry-run",
       "more than one TOML value"},
      {"sweep " + tiny + " --set 'model.t_end=4 model.seed=3' --dry-run", "model.t_end"},
      {"sweep " + tiny + " --set \"$(printf 'model.t_end=\\001\\033[31m')\" --dry-run", "\\x01\\x1b[31m"},
      {"sweep " + tiny + " --set 'sweep.initial_states_file=\"" + (s.root / "states.csv").string() +
           "\"' --dry-run",
       "\\x1b[2J"}};
  for (const auto& [args, says] : bad) {
    const Result r = run(args, s.root);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("podia: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(std::none_of(r.err.begin(), r.err.end() - 1, [](char c) { return (unsigned char)c < 0x20; }))
        << "a raw control byte in: " << r.err;
  }
  // a dry run checks without a folder to write into; a real one needs --out
  EXPECT_EQ(run("sweep " + tiny + " --dry-run", s.root).rc, 0);
  EXPECT_EQ(run("boundary --preset boundary-fmax --dry-run", s.root).rc, 0);
  const Result r = run("sweep " + tiny, s.root);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// ---- movies --------------------------------------------------------------------------------------

#if PODIA_HAVE_RENDER
TEST_F(Faults, AMovieWhoseWriteFailsIsExitOneAndTheOldMovieStays) {
  Scratch s("movie");
  const fs::path dir = s.root / "run", log = s.root / "trace";
  ASSERT_EQ(run("simulate --preset walker2 --set t_end=1 --no-images --movie --out " + q(dir), s.root).rc, 0);
  if (!fs::exists(dir / "run.mp4")) GTEST_SKIP() << "this OpenCV has no H.264 encoder (it wrote run.avi)";
  const std::string old = slurp(dir / "run.mp4");
  for (const char* inject : {"write:error=EIO:when=2", "write:error=ENOSPC:when=1+"}) {
    const Result r = run("render --movie " + q(dir), s.root,
                         strace_on(dir / ".run.mp4.podia.tmp.d" / "run.mp4", inject, log));
    EXPECT_TRUE(injected(log)) << inject;
    EXPECT_EQ(r.rc, 1) << inject << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1) << r.err;
    EXPECT_NE(r.err.find((dir / "run.mp4").string() + ": writing the movie failed"), std::string::npos)
        << r.err;
    EXPECT_TRUE(slurp(dir / "run.mp4") == old) << inject << ": the old movie is gone";
    EXPECT_FALSE(fs::exists(dir / "run.avi")) << inject << ": fell back to MJPG after a failed write";
    EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir)[0];
  }
  // the encoder's writes all done, the sync of the movie fails: the same
  const Result f = run("render --movie " + q(dir), s.root,
                       strace_on(dir / ".run.mp4.podia.tmp.d" / "run.mp4", "fsync:error=EIO:when=1", log));
  EXPECT_TRUE(injected(log));
  EXPECT_EQ(f.rc, 1) << f.err;
  EXPECT_NE(f.err.find((dir / "run.mp4").string() + ": fsync failed: Input/output error"), std::string::npos)
      << f.err;
  EXPECT_TRUE(slurp(dir / "run.mp4") == old) << "fsync: the old movie is gone";
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir)[0];
  // and with the disk well again, the movie is written (under its temporary, renamed)
  const Result r = run("render --movie " + q(dir), s.root);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "run.mp4"));
  EXPECT_TRUE(leftovers(dir).empty());
}
#endif

// ---- fuzz ---------------------------------------------------------------------------------------

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

/// A damaged checkpoint `partial` that --resume accepted, against the `resumed` results.csv and
/// the reference `whole`: the header and the row count are the reference's; every row after
/// the checkpoint's whole rows (integrated again) and every row the damage left intact is the
/// reference's row, byte for byte. (A row whose measures the damage changed into other valid
/// numbers is kept as read: the checkpoint is trusted, as a resume must.)
void expect_resumed_from(const std::string& partial, const std::string& resumed, const std::string& whole) {
  const std::vector<std::string> got = lines(resumed), want = lines(whole);
  const std::vector<std::string> kept = lines(partial.substr(0, partial.rfind('\n') + 1));
  ASSERT_EQ(got.size(), want.size()) << resumed;
  EXPECT_EQ(got[0], want[0]);
  for (std::size_t i = 1; i < want.size(); ++i) {
    const bool from_checkpoint = i < kept.size();
    if (!from_checkpoint || kept[i] == want[i]) {
      EXPECT_EQ(got[i], want[i]) << "row " << i << (from_checkpoint ? ", intact in the checkpoint" : "")
                                 << "\ncheckpoint:\n"
                                 << partial;
    }
  }
}

TEST_F(Faults, FuzzedSweepFilesStatesFilesAndCheckpointsExitZeroOrTwo) {
  Scratch s("fuzz");
  const std::string states =
      "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9,y0\n"
      "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4,1\n0.3,0.2,0.1,0,-0.1,-0.2,-0.3,0.4,0.5,0.1,1.1\n";
  const std::string toml =
      "[model]\npreset = \"crawl\"\ngamma = 50.0\nt_end = 4\ndt = 0.01\n"
      "[sweep]\nmg = {from = 0.5, to = 3.0, steps = 3}\nfmax = [0.5, 1.0, 1.5]\ninitial_states = 2\n"
      "order = [\"mg\", \"fmax\"]\n[measure]\nmetric_from = 3\nmetric_to = 4\nspectrum_from = 2\n"
      "spectrum_to = 4\nstroke_from = 2\nstroke_to = 4\n[rule]\nstall_speed = 0.05\nbounce_p = 0.8\n";
  const std::string toml_states =
      "[model]\npreset = \"crawl\"\nt_end = 4\n[sweep]\nfmax = [0.8, 1.2]\ninitial_states_file = "
      "\"states.csv\"\n";
  std::mt19937 rng(20261218);
  int cases = 0, accepted = 0, resumed = 0;
  auto check = [&](const std::string& what, const std::string& args) {
    const Result r = run(args, s.root);
    ++cases;
    accepted += r.rc == 0;
    EXPECT_TRUE(r.rc == 0 || r.rc == 2) << what << ": exit " << r.rc << "\n" << r.err;
    if (r.rc == 2) {
      EXPECT_NE(r.err.find("podia: error:"), std::string::npos) << what << ": " << r.err;
    }
    return r.rc;
  };
  const fs::path out = s.root / "never";
  for (int i = 0; i < 100; ++i) {  // sweep files: resolved and checked, not run (--dry-run)
    std::string t = toml;
    for (int k = 0, edits = 1 + int(rng() % 3); k < edits; ++k) t = podia::test::mutate(t, rng);
    spit(s.root / "sweep.toml", t);
    if (check("sweep file\n" + t, "sweep " + q(s.root / "sweep.toml") + " --dry-run --out " + q(out)) != 0 &&
        HasFailure())
      break;
  }
  for (int i = 0; i < 40; ++i) {  // initial_states_file CSVs
    std::string c = states;
    for (int k = 0, edits = 1 + int(rng() % 3); k < edits; ++k) c = podia::test::mutate(c, rng);
    spit(s.root / "states.csv", c);
    spit(s.root / "states.toml", toml_states);
    if (check("states file\n" + c, "sweep " + q(s.root / "states.toml") + " --dry-run --out " + q(out)) !=
            0 &&
        HasFailure())
      break;
  }
  EXPECT_FALSE(fs::exists(out)) << "a dry run wrote something";
  // checkpoints: a cut, damaged .results.csv.partial beside its identity, resumed for real
  const std::string whole = slurp(ref("results.csv"));
  for (int i = 0; i < 12; ++i) {
    const fs::path dir = s.root / ("ck" + std::to_string(i));
    fs::create_directories(dir);
    fs::copy_file(ref(".podia-sweep.json"), dir / ".podia-sweep.json");
    std::string p = whole.substr(0, whole.size() * (1 + rng() % 9) / 10);
    for (int k = 0, edits = 1 + int(rng() % 3); k < edits; ++k) p = podia::test::mutate(p, rng);
    spit(dir / ".results.csv.partial", p);
    const int rc = check("checkpoint\n" + p, "sweep " + tiny + " --resume --out " + q(dir));
    if (rc != 0 && HasFailure()) break;
    EXPECT_TRUE(leftovers(dir).empty());
    if (rc == 0) {  // accepted: compared with the reference
      ++resumed;
      expect_resumed_from(p, slurp(dir / "results.csv"), whole);
    }
    fs::remove_all(dir);
  }
  EXPECT_EQ(cases, 152);
  EXPECT_GT(resumed, 0) << "no damaged checkpoint was accepted, so none was compared";
  EXPECT_GT(accepted, 10) << "the mutations should leave some inputs valid";
}

}  // namespace
