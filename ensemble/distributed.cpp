#include "ensemble/distributed.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/io.hpp"

#if PODIA_HAVE_MPI
#include <mpi.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>
#endif

namespace podia {

std::uint64_t fingerprint(std::string_view text) { return io::fnv1a64(text); }

std::uint64_t sweep_key(const SweepSpec& spec, Precision precision) {
  std::string text = spec.to_json().dump();
  text += precision == Precision::f64 ? "|f64|" : "|f32|";
  auto bytes = [&](const std::vector<double>& v) {
    text.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
    text += '|';
  };
  for (const auto& s : spec.state_theta) bytes(s);
  bytes(spec.state_y0);
  return fingerprint(text);
}

namespace {

/// PODIA_MPI=0: never start MPI (and trust the user that this is one task).
bool mpi_refused() {
  const char* f = std::getenv("PODIA_MPI");
  return f && std::strcmp(f, "0") == 0;
}

/// How many processes a launcher says it started (1 when none says): mpirun, PMI, srun.
long launched_tasks() {
  long n = 1;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"})
    if (const char* x = std::getenv(v)) n = std::max(n, std::strtol(x, nullptr, 10));
  return n;
}

Distributed g_world;

}  // namespace

#if !PODIA_HAVE_MPI

// ---- one process: the build has no MPI ---------------------------------------------------

bool Distributed::enabled() { return false; }
Distributed Distributed::world() { return g_world; }

bool mpi_init(int*, char***) {
  if (!mpi_refused() && launched_tasks() > 1)
    throw std::runtime_error("started as " + std::to_string(launched_tasks()) +
                             " tasks, but this podia was built without MPI: each would write the whole sweep "
                             "(rebuild with PODIA_WITH_MPI=ON, or run one task)");
  return false;
}

int mpi_finalize(int rc) { return rc; }

void run_distributed(const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first,
                     std::int64_t count, const std::function<RunInput(std::int64_t)>& make,
                     const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done) {
  run_ensemble(cfg, opt, first, count, make, done);
}

void check_same_everywhere(std::uint64_t) {}

void note_saved_before(std::int64_t) {}

#else

// ---- MPI ------------------------------------------------------------------------------------

namespace {

bool g_mpi = false;  // MPI_Init was called by us

/// Whether an MPI launcher started this process (or PODIA_MPI=1 says so).
bool launched_by_mpi() {
  if (const char* f = std::getenv("PODIA_MPI")) return std::strcmp(f, "0") != 0;
  // Open MPI's mpirun, PMIx (srun --mpi=pmix, prterun), PMI-1/2 (MPICH, Intel MPI, srun --mpi=pmi2)
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

constexpr int kTagResult =
    1;  // worker -> 0: WireHeader + count runs of kWireRun bytes (count 0: "give me work")
constexpr int kTagWork = 2;  // 0 -> worker: WireHeader (count 0: "stop")

struct WireHeader {
  std::int64_t begin, count;
};

/// One run's measures on the wire: the fields of PODIA_RUN_MEASURES in order, each as its
/// raw bits (double: 8 bytes; int, Failure, Gait: an int32), so rank 0 writes the bits the
/// worker computed. The layout is ours, not the compiler's, so padding never travels.
std::size_t wire_size(double) { return sizeof(double); }
std::size_t wire_size(int) { return sizeof(std::int32_t); }
std::size_t wire_size(analysis::Failure) { return sizeof(std::int32_t); }
std::size_t wire_size(analysis::Gait) { return sizeof(std::int32_t); }

std::byte* put_wire(std::byte* at, double v) {
  std::memcpy(at, &v, sizeof v);
  return at + sizeof v;
}
template <class I>
std::byte* put_wire(std::byte* at, I v) {
  const std::int32_t w = std::int32_t(v);
  std::memcpy(at, &w, sizeof w);
  return at + sizeof w;
}
const std::byte* get_wire(const std::byte* at, double& v) {
  std::memcpy(&v, at, sizeof v);
  return at + sizeof v;
}
template <class I>
const std::byte* get_wire(const std::byte* at, I& v) {
  std::int32_t w;
  std::memcpy(&w, at, sizeof w);
  v = I(w);
  return at + sizeof w;
}

/// Bytes of one run on the wire.
const std::size_t kWireRun = [] {
  const analysis::RunMeasures m;
  std::size_t n = 0;
#define PODIA_X(type, name, init, meaning) n += wire_size(m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return n;
}();
static_assert(std::is_trivially_copyable_v<WireHeader>);

std::byte* pack(std::byte* at, const analysis::RunMeasures& m) {
#define PODIA_X(type, name, init, meaning) at = put_wire(at, m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return at;
}

const std::byte* unpack(const std::byte* at, analysis::RunMeasures& m) {
#define PODIA_X(type, name, init, meaning) at = get_wire(at, m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return at;
}

/// A result message: header then runs, in one buffer.
std::vector<std::byte> result_message(std::int64_t begin, std::span<const analysis::RunMeasures> runs) {
  std::vector<std::byte> buf(sizeof(WireHeader) + runs.size() * kWireRun);
  const WireHeader h{begin, std::int64_t(runs.size())};
  std::memcpy(buf.data(), &h, sizeof h);
  std::byte* at = buf.data() + sizeof h;
  for (const analysis::RunMeasures& m : runs) at = pack(at, m);
  return buf;
}

/// Integrates [begin, begin + n) with this rank's threads into one vector.
std::vector<analysis::RunMeasures> integrate(const EngineConfig& cfg, const EngineOptions& opt,
                                             std::int64_t begin, std::int64_t n,
                                             const std::function<RunInput(std::int64_t)>& make) {
  std::vector<analysis::RunMeasures> out(static_cast<std::size_t>(n));
  run_ensemble(cfg, opt, begin, n, make, [&](std::int64_t b, std::span<const analysis::RunMeasures> blk) {
    std::copy(blk.begin(), blk.end(), out.begin() + (b - begin));
  });
  return out;
}

// ---- what rank 0 says if it is stopped (a peer died, or the job was cancelled) ----------

std::atomic<std::int64_t> g_saved{-1};        // runs handed to `done` so far (-1: no sweep running)
std::atomic<std::int64_t> g_saved_before{0};  // rows already in the checkpoint before `first`

void put_text(const char* s) { (void)!write(STDERR_FILENO, s, std::strlen(s)); }

extern "C" void on_stop_signal(int sig) {
  // async-signal-safe only: write(2), no stdio, no allocation
  char num[24];
  std::int64_t v = g_saved.load() + g_saved_before.load();
  int n = 0;
  do {
    num[sizeof num - 2 - n++] = char('0' + v % 10);
    v /= 10;
  } while (v > 0 && n < 20);
  num[sizeof num - 1] = '\0';
  put_text("\npodia: rank 0 stopped (a rank of the MPI job failed, or the job was cancelled); the first ");
  put_text(num + sizeof num - 1 - n);
  put_text(" runs are saved in the checkpoint: rerun the same command with --resume (any number of ranks)\n");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// Rank 0: hands out blocks, integrates blocks on a helper thread, calls `done` in run order.
void run_master(const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first, std::int64_t count,
                const std::function<RunInput(std::int64_t)>& make,
                const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done,
                int size) {
  // Blocks: a multiple of (chunk x threads), so every thread of a rank has a chunk, and at
  // most 4 of them (run_ensemble's own block) -- smaller when that leaves fewer than ~8
  // blocks a rank, since dynamic balance needs several blocks per rank.
  const std::int64_t unit = std::int64_t(std::max(1, opt.chunk)) * std::max(1, opt.threads);
  const std::int64_t want = (count + std::int64_t(size) * 8 * unit - 1) / (std::int64_t(size) * 8 * unit);
  // (a message stays under 128 MiB: MPI counts bytes in an int)
  const std::int64_t block = std::min<std::int64_t>(unit * std::clamp<std::int64_t>(want, 1, 4), 1 << 20);
  const std::int64_t blocks = count > 0 ? (count + block - 1) / block : 0;
  std::atomic<std::int64_t> next{0};  // the next block to hand out, rank 0's helper included
  auto range = [&](std::int64_t b) {
    const std::int64_t begin = first + b * block;
    return WireHeader{begin, std::min(block, first + count - begin)};
  };

  // blocks that arrived ahead of the prefix, by first run (rank 0 keeps them until it is whole)
  std::mutex mu;  // guards `arrived`
  std::map<std::int64_t, std::vector<analysis::RunMeasures> > arrived;
  auto arrive = [&](std::int64_t begin, std::vector<analysis::RunMeasures> runs) {
    std::lock_guard lock(mu);
    arrived.emplace(begin, std::move(runs));
  };

  // rank 0 computes too: a helper thread takes blocks from the same counter
  std::atomic<bool> stop{false}, helper_done{false};
  std::exception_ptr helper_error;
  std::thread helper([&] {
    try {
      for (std::int64_t b; !stop.load() && (b = next.fetch_add(1)) < blocks;) {
        const WireHeader r = range(b);
        arrive(r.begin, integrate(cfg, opt, r.begin, r.count, make));
      }
    } catch (...) {
      helper_error = std::current_exception();
    }
    helper_done.store(true);
  });
  struct Join {  // on any exit: no new blocks for the helper, and wait for its current one
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop.store(true);
      if (t.joinable()) t.join();
    }
  } join{stop, helper};

  g_saved.store(first);
  struct sigaction sa {
  }, old_term{}, old_int{};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGINT, &sa, &old_int);
  struct Restore {
    struct sigaction *term, *intr;
    ~Restore() {
      sigaction(SIGTERM, term, nullptr);
      sigaction(SIGINT, intr, nullptr);
      g_saved.store(-1);
    }
  } restore{&old_term, &old_int};

  int working = size - 1;  // ranks not yet told to stop
  std::int64_t prefix = first;
  std::vector<std::byte> buf;
  auto idle = std::chrono::microseconds(50);
  while (true) {
    bool busy = false;
    // 1. a worker returned a block (or asked for its first): keep it, hand it the next one
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      busy = true;
      int bytes = 0;
      MPI_Get_count(&st, MPI_BYTE, &bytes);
      buf.resize(std::size_t(bytes));
      MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      WireHeader h;
      std::memcpy(&h, buf.data(), sizeof h);
      if (h.count > 0) {
        if (std::size_t(bytes) != sizeof h + std::size_t(h.count) * kWireRun)
          throw std::runtime_error("MPI: a result message of " + std::to_string(bytes) +
                                   " bytes does not hold " + std::to_string(h.count) + " runs");
        std::vector<analysis::RunMeasures> runs(std::size_t(h.count));
        const std::byte* at = buf.data() + sizeof h;
        for (analysis::RunMeasures& m : runs) at = unpack(at, m);
        arrive(h.begin, std::move(runs));
      }
      const std::int64_t b = stop.load() ? blocks : next.fetch_add(1);
      const WireHeader work = b < blocks ? range(b) : WireHeader{0, 0};
      MPI_Send(&work, sizeof work, MPI_BYTE, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
      working -= work.count == 0;
    }
    // 2. the blocks that extend the prefix go to `done`, in run order
    while (true) {
      std::vector<analysis::RunMeasures> runs;
      {
        std::lock_guard lock(mu);
        auto it = arrived.find(prefix);
        if (it == arrived.end()) break;
        runs = std::move(it->second);
        arrived.erase(it);
      }
      busy = true;
      done(prefix, runs);
      prefix += std::int64_t(runs.size());
      g_saved.store(prefix);
    }
    if (helper_done.load() && helper_error) std::rethrow_exception(helper_error);
    if (working == 0 && helper_done.load() && prefix == first + count) break;
    // Open MPI's blocking receive spins a core; rank 0's cores belong to its helper's threads
    if (busy)
      idle = std::chrono::microseconds(50);
    else {
      std::this_thread::sleep_for(idle);
      idle = std::min<std::chrono::microseconds>(2 * idle, std::chrono::milliseconds(2));
    }
  }
}

/// Any rank but 0: asks for a block, integrates it, returns it (the return asks for the next).
void run_worker(const EngineConfig& cfg, const EngineOptions& opt,
                const std::function<RunInput(std::int64_t)>& make) {
  std::vector<std::byte> msg = result_message(0, {});
  while (true) {
    MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
    WireHeader work;
    MPI_Recv(&work, sizeof work, MPI_BYTE, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (work.count == 0) return;
    msg = result_message(work.begin, integrate(cfg, opt, work.begin, work.count, make));
  }
}

}  // namespace

bool Distributed::enabled() { return true; }
Distributed Distributed::world() { return g_world; }

bool mpi_init(int* argc, char*** argv) {
  if (mpi_refused()) return false;
  if (!launched_by_mpi()) {
    if (launched_tasks() > 1)
      throw std::runtime_error("srun started " + std::to_string(launched_tasks()) +
                               " tasks that MPI cannot see (no PMI): each would write the whole sweep; use "
                               "srun --mpi=pmix (or pmi2), or mpirun");
    return false;
  }
  // Only the thread that called MPI_Init calls MPI (rank 0's helper and TBB's threads never do).
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  if (provided < MPI_THREAD_FUNNELED) {
    if (g_world.root())
      std::fprintf(stderr, "podia: error: this MPI cannot run threads (MPI_THREAD_FUNNELED)\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (g_world.size == 1 && launched_tasks() > 1)
    throw std::runtime_error("started as " + std::to_string(launched_tasks()) +
                             " tasks but MPI sees one: use srun --mpi=pmix (or pmi2) matching this MPI");
  return true;
}

int mpi_finalize(int rc) {
  if (!g_mpi) return rc;
  if (rc != 0 && g_world.size > 1) {
    std::fflush(stdout);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, rc);  // the others may be waiting for this rank: end them all
  }
  g_mpi = false;
  MPI_Finalize();
  return rc;
}

void note_saved_before(std::int64_t rows) { g_saved_before.store(rows); }

void run_distributed(const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first,
                     std::int64_t count, const std::function<RunInput(std::int64_t)>& make,
                     const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done) {
  const Distributed w = g_world;
  if (w.size == 1) return run_ensemble(cfg, opt, first, count, make, done);
  if (w.root()) {
    run_master(cfg, opt, first, std::max<std::int64_t>(0, count), make, done, w.size);
  } else {
    try {
      run_worker(cfg, opt, make);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "podia: error on rank %d: %s\n", w.rank, e.what());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
}

void check_same_everywhere(std::uint64_t key) {
  const Distributed w = g_world;
  if (w.size == 1) return;
  std::vector<std::uint64_t> keys(w.root() ? std::size_t(w.size) : 1);
  MPI_Gather(&key, 1, MPI_UINT64_T, keys.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  if (!w.root()) return;  // a mismatch aborts the job from rank 0
  for (int r = 1; r < w.size; ++r)
    if (keys[std::size_t(r)] != key)
      throw std::runtime_error(
          "rank " + std::to_string(r) +
          " resolved a different sweep than rank 0 (another config file, preset or --set "
          "on that node?)");
}

#endif

void broadcast_runs(std::vector<std::int64_t>& runs) {
#if PODIA_HAVE_MPI
  if (Distributed::world().size <= 1) return;
  long long n = (long long)runs.size();
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  runs.resize(std::size_t(n));
  if (n > 0) MPI_Bcast(runs.data(), int(n), MPI_INT64_T, 0, MPI_COMM_WORLD);
#else
  (void)runs;
#endif
}

}  // namespace podia
