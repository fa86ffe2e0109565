// The command-line fuzz (issue 32): 2,200 mutated inputs, from a fixed seed, each
// run through podia's command line (podia_main, apps/cli.hpp) in a forked child. Every input
// must give
//   - no crash (the child ends by exit, not by a signal),
//   - no hang (the child is killed by SIGALRM after 20 s; that counts as a hang),
//   - an exit code of 0, 1 or 2, with "podia: error:" on stderr when it is not 0,
//   - on exit 1 or 2, the folder it worked in exactly as it was (every file's bytes, every
//     name): a refused or failed command writes nothing.
// Inputs: sweep files and initial_states_file CSVs (--dry-run), simulate configs, --set values
// and ground profiles (run for real, t_end 0.3), boundary files (small searches, run; some
// find nothing), converge --set values, results of a sweep and of a run for render, and
// damaged checkpoints (resumed for real). Forking the loaded test process costs about a
// millisecond where starting podia costs 150 ms of loading its libraries, which is what keeps
// 2,200 inputs inside the default suite.
//
//     build/tests/podia_fuzz_cli [--seed N] [--scale K]    (K times the inputs; default 1)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.hpp"
#include "tests/fuzz_mutate.hpp"

namespace fs = std::filesystem;

namespace {

constexpr unsigned kHangSeconds = 20;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// Every entry under `dir`: its kind and, for a file, its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  if (!fs::exists(dir)) return s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_symlink())
      s[name] = "link:" + fs::read_symlink(e.path()).string();
    else if (e.is_directory())
      s[name] = "dir";
    else
      s[name] = "file:" + slurp(e.path());
  }
  return s;
}

struct Outcome {
  int rc = -1;      // exit code, or -1
  int signal = 0;   // the signal that ended it (SIGALRM: a hang)
  std::string err;  // stderr
};

/// podia ARGS in a forked child, stdout and stderr to files in `logs` (outside the folder the
/// command works in).
Outcome run(const std::vector<std::string>& args, const fs::path& logs) {
  const fs::path out = logs / "stdout", err = logs / "stderr";
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(3);
  }
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) ::_exit(99);
    ::alarm(kHangSeconds);
    std::vector<std::string> a = {"podia"};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int rc = podia_main(static_cast<int>(a.size()), argv.data());
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(rc);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  Outcome o;
  if (WIFEXITED(status)) o.rc = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.err = slurp(err);
  return o;
}

struct Fuzz {
  fs::path root, logs;
  std::mt19937 rng;
  int cases = 0, failures = 0, compared = 0, nothing_found = 0;
  bool show = false;  // --show: a few messages of each kind and exit code
  std::map<std::pair<std::string, int>, int> shown;
  std::map<std::string, std::map<int, int>> by_kind;  // kind -> exit code -> count

  /// One input: `prepare` writes the case folder `dir` afresh, then podia runs `args`.
  void check(const std::string& kind, const std::string& input, const fs::path& dir,
             const std::vector<std::string>& args) {
    const auto before = snapshot(dir);
    const Outcome o = run(args, logs);
    ++cases;
    ++by_kind[kind][o.signal ? 128 + o.signal : o.rc];
    if (show && o.rc > 0 && shown[{kind, o.rc}]++ < 3)
      std::printf("  [%s exit %d] %s", kind.c_str(), o.rc, o.err.c_str());
    nothing_found += o.rc == 2 && o.err.find("no crossing") != std::string::npos;
    std::string why;
    if (o.signal == SIGALRM)
      why = "hung (over " + std::to_string(kHangSeconds) + " s)";
    else if (o.signal)
      why = "crashed (signal " + std::to_string(o.signal) + ")";
    else if (o.rc != 0 && o.rc != 1 && o.rc != 2)
      why = "exit " + std::to_string(o.rc);
    else if (o.rc != 0 && o.err.find("podia: error:") == std::string::npos)
      why = "exit " + std::to_string(o.rc) + " without 'podia: error:'";
    else if (o.rc != 0 && (++compared, snapshot(dir) != before)) {
      why = "exit " + std::to_string(o.rc) + " changed the folder:";
      const auto after = snapshot(dir);
      for (const auto& [k, v] : after)
        if (!before.count(k) || before.at(k) != v) why += " +" + k;
      for (const auto& [k, v] : before)
        if (!after.count(k)) why += " -" + k;
    }
    if (!why.empty()) {
      ++failures;
      if (failures <= 20) {
        std::string cmd;
        for (const auto& a : args) cmd += " '" + a + "'";
        std::printf("FAIL %s #%d: %s\n  podia%s\n  stderr: %s\n  input:\n%s\n", kind.c_str(), cases,
                    why.c_str(), cmd.c_str(), o.err.c_str(), input.c_str());
      }
    }
  }

  /// 1 to 3 random edits of `text` (or `edits` of them).
  std::string mutated(std::string text, int edits = 0) {
    if (edits == 0) edits = 1 + int(rng() % 3);
    for (int k = 0; k < edits; ++k) text = podia::test::mutate(text, rng);
    return text;
  }

  /// A fresh, empty case folder.
  fs::path fresh(const std::string& name) {
    const fs::path d = root / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }
};

const std::string kSweep =
    "[model]\npreset = \"crawl\"\ngamma = 50.0\nt_end = 4\ndt = 0.01\n"
    "[sweep]\nmg = {from = 0.5, to = 3.0, steps = 3}\nfmax = [0.5, 1.0, 1.5]\ninitial_states = 2\n"
    "order = [\"mg\", \"fmax\"]\n[measure]\nmetric_from = 3\nmetric_to = 4\nspectrum_from = 2\n"
    "spectrum_to = 4\nstroke_from = 2\nstroke_to = 4\n[rule]\nstall_speed = 0.05\nbounce_p = 0.8\n";
const std::string kStates =
    "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9,y0\n"
    "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4,1\n0.3,0.2,0.1,0,-0.1,-0.2,-0.3,0.4,0.5,0.1,1.1\n";
const std::string kRun =
    "feet = 10\nspacing = 1.0\nfmax = 1.0\nmg = 1.5\ngamma = 50.0\ncx = 1.0\ncb = 10.0\n"
    "theta0 = [0.1, -0.2, 0.3, -0.4, 0.5, 0.2, -0.1, 0.4, -0.3, 0.0]\ny0 = 1.0\nseed = 3\n"
    "terrain = \"wavy\"\nwave_amplitude = 0.2\nwave_length = 1.0\nt_end = 0.3\ndt = 0.01\nsample_dt = 0.05\n";
const std::string kBoundary =
    "[model]\npreset = \"crawl\"\nt_end = 4\n[sweep]\nfmax = {from = 0.2, to = 3.2, steps = 4}\n"
    "initial_states = 2\n[measure]\nmetric_from = 3\nmetric_to = 4\nspectrum_from = 2\nspectrum_to = 4\n"
    "stroke_from = 2\nstroke_to = 4\n[boundary]\nresolution = 0.5\n";
const std::string kProfile = "x,y\n# a ridge\n-50,0\n-1,0\n0,0.1\n1.5,0.05\n3,0.2\n50,0.2\n";
const std::vector<std::string> kSets = {"fmax=1.35",        "mg=0.5",           "terrain=\"stairs\"",
                                        "dtheta=0.5",       "theta0=[0.1,0.2]", "tau=0.2",
                                        "bias=-0.3",        "incline=30.0",     "adhesion=2.0",
                                        "switch_band=0.01", "sample_dt=0.1",    "max_events=4"};

}  // namespace

int main(int argc, char** argv) {
  unsigned seed = 20261224;
  int scale = 1;
  bool show = false;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--show") show = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--seed") seed = static_cast<unsigned>(std::stoul(argv[i + 1]));
    if (k == "--scale") scale = std::max(1, std::atoi(argv[i + 1]));
  }
  const auto start = std::chrono::steady_clock::now();
  Fuzz f;
  f.rng.seed(seed);
  f.show = show;
  f.root = fs::temp_directory_path() / ("podia_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(f.root);
  f.logs = f.root / "logs";
  fs::create_directories(f.logs);

  // References made once, unmutated: a finished tiny sweep (with its checkpoint identity) and a run.
  const fs::path ref_sweep = f.root / "ref_sweep", ref_run = f.root / "ref_run";
  spit(f.root / "ref.toml", kSweep);
  const std::vector<std::string> sweep_args = {
      "sweep", (f.root / "ref.toml").string(), "--threads", "1", "--chunk", "3", "--no-images", "--quiet"};
  {
    auto a = sweep_args;
    a.insert(a.end(), {"--out", ref_sweep.string()});
    spit(f.root / "run.toml", kRun);
    const Outcome s = run(a, f.logs);
    const Outcome r =
        run({"simulate", "--config", (f.root / "run.toml").string(), "--out", ref_run.string()}, f.logs);
    if (s.rc != 0 || r.rc != 0 || !fs::exists(ref_sweep / "results.csv") ||
        !fs::exists(ref_run / "trajectory.csv")) {
      std::printf("fuzz: the reference sweep or run failed: %s%s\n", s.err.c_str(), r.err.c_str());
      return 1;
    }
  }
  const std::string whole = slurp(ref_sweep / "results.csv");

  for (int i = 0; i < 600 * scale; ++i) {  // sweep files, resolved and checked (--dry-run)
    const fs::path d = f.fresh("case");
    const std::string t = f.mutated(kSweep);
    spit(d / "sweep.toml", t);
    f.check("sweep-file", t, d,
            {"sweep", (d / "sweep.toml").string(), "--dry-run", "--out", (d / "out").string()});
  }
  for (int i = 0; i < 300 * scale; ++i) {  // initial_states_file CSVs (--dry-run)
    const fs::path d = f.fresh("case");
    const std::string c = f.mutated(kStates);
    spit(d / "states.csv", c);
    spit(d / "states.toml",
         "[model]\npreset = \"crawl\"\nt_end = 4\n[sweep]\nfmax = [0.8, 1.2]\ninitial_states_file = \"" +
             (d / "states.csv").string() + "\"\n");
    f.check("states-file", c, d,
            {"sweep", (d / "states.toml").string(), "--dry-run", "--out", (d / "out").string()});
  }
  for (int i = 0; i < 400 * scale; ++i) {  // simulate configs, run
    const fs::path d = f.fresh("case");
    const std::string t = f.mutated(kRun);
    spit(d / "run.toml", t);
    f.check(
        "simulate-config", t, d,
        {"simulate", "--config", (d / "run.toml").string(), "--no-images", "--out", (d / "out").string()});
  }
  for (int i = 0; i < 200 * scale; ++i) {  // --set values on a preset, run
    const fs::path d = f.fresh("case");
    const std::string s = f.mutated(kSets[f.rng() % kSets.size()]);
    f.check("simulate-set", s, d,
            {"simulate", "--preset", "crawl", "--set", "t_end=0.3", "--set", s, "--no-images", "--out",
             (d / "out").string()});
  }
  for (int i = 0; i < 300 * scale; ++i) {  // ground profiles, run
    const fs::path d = f.fresh("case");
    const std::string p = f.mutated(kProfile);
    spit(d / "ground.csv", p);
    f.check("profile-file", p, d,
            {"simulate", "--config", (f.root / "run.toml").string(), "--set", "terrain=\"profile\"", "--set",
             "profile_file=\"" + (d / "ground.csv").string() + "\"", "--no-images", "--out",
             (d / "out").string()});
  }
  for (int i = 0; i < 100 * scale; ++i) {  // boundary searches, run; every other one over a range
    const fs::path d = f.fresh("case");    // with no crossing, refused after its runs (exit 2)
    std::string base = kBoundary;
    if (i % 2) {
      base.replace(base.find("from = 0.2, to = 3.2"), 20, "from = 0.9, to = 1.1");
      base.replace(base.find("resolution = 0.5"), 16, "resolution = 0.05");
    }
    // (one edit of the range with no crossing, so that some still reach their runs; its
    // first case is the unmutated search, so that the refusal after the runs is always tried)
    const std::string t = i == 1 ? base : f.mutated(base, i % 2 ? 1 : 0);
    spit(d / "boundary.toml", t);
    f.check(i % 2 ? "boundary-none" : "boundary-file", t, d,
            {"boundary", (d / "boundary.toml").string(), "--threads", "1", "--no-images", "--quiet", "--out",
             (d / "out").string()});
  }
  for (int i = 0; i < 100 * scale; ++i) {  // converge with --set values (a ladder of two steps)
    const fs::path d = f.fresh("case");
    const std::string s = f.mutated(kSets[f.rng() % kSets.size()]);
    f.check("converge-set", s, d,
            {"converge", "--preset", "walker2", "--set", "t_end=1", "--set", s, "--dts", "0.04,0.02",
             "--no-images", "--out", (d / "out").string()});
  }
  const char* sweep_files[] = {"results.csv", "cells.csv", "sweep.json"};
  const char* run_files[] = {"trajectory.csv", "events.csv", "run.json"};
  for (int i = 0; i < 50 * scale; ++i) {  // a sweep's results for render
    const fs::path d = f.fresh("case");
    fs::copy(ref_sweep, d / "sweep");
    const fs::path file = d / "sweep" / sweep_files[f.rng() % 3];
    const std::string m = f.mutated(slurp(file));
    spit(file, m);
    f.check("render-sweep", file.filename().string() + ":\n" + m, d, {"render", (d / "sweep").string()});
  }
  for (int i = 0; i < 50 * scale; ++i) {  // a run's results for render
    const fs::path d = f.fresh("case");
    fs::copy(ref_run, d / "run");
    fs::remove(d / "run" / "run.png");
    const fs::path file = d / "run" / run_files[f.rng() % 3];
    const std::string m = f.mutated(slurp(file));
    spit(file, m);
    f.check("render-run", file.filename().string() + ":\n" + m, d, {"render", (d / "run").string()});
  }
  int resumed = 0;
  for (int i = 0; i < 100 * scale; ++i) {  // damaged checkpoints, resumed for real
    const fs::path d = f.fresh("case");
    fs::copy_file(ref_sweep / ".podia-sweep.json", d / ".podia-sweep.json");
    const std::string p = f.mutated(whole.substr(0, whole.size() * (1 + f.rng() % 9) / 10));
    spit(d / ".results.csv.partial", p);
    auto a = sweep_args;
    a.insert(a.end(), {"--resume", "--out", d.string()});
    const int before = f.failures;
    f.check("checkpoint", p, d, a);
    if (f.failures == before && fs::exists(d / "results.csv")) {
      ++resumed;  // accepted: the header and the row count are the reference's
      const std::string got = slurp(d / "results.csv");
      if (got.substr(0, got.find('\n')) != whole.substr(0, whole.find('\n')) ||
          std::count(got.begin(), got.end(), '\n') != std::count(whole.begin(), whole.end(), '\n')) {
        ++f.failures;
        std::printf("FAIL checkpoint: a resume from this checkpoint wrote another table\n%s\n", p.c_str());
      }
    }
  }
  fs::remove_all(f.root);

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "fuzz: seed %u, %d inputs, %d failures, %d damaged checkpoints accepted, %d folders compared "
      "after a non-zero exit, %.1f s\n",
      seed, f.cases, f.failures, resumed, f.compared, secs);
  int accepted = 0;
  for (const auto& [kind, codes] : f.by_kind) {
    std::printf("  %-16s", kind.c_str());
    for (const auto& [code, n] : codes) std::printf("  exit %d: %d", code, n);
    std::printf("\n");
    accepted += codes.count(0) ? codes.at(0) : 0;
  }
  // not vacuous: some mutants must be valid and run, and every kind must have been tried
  std::printf("  (%d boundary searches found nothing after their runs)\n", f.nothing_found);
  if (f.cases < 2200 * scale || accepted < 100 || resumed == 0 || f.nothing_found == 0) {
    std::printf("fuzz: too few inputs tried or accepted (%d tried, %d accepted, %d resumed)\n", f.cases,
                accepted, resumed);
    return 1;
  }
  return f.failures == 0 ? 0 : 1;
}
