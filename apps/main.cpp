/// podia's `main`: the signal clean-up and MPI around the command line of apps/podia.cpp
/// (podia_main, which the fuzz test, tests/fuzz/, calls in forked children).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "apps/cli.hpp"
#include "ensemble/distributed.hpp"
#include "io/io.hpp"

namespace {

/// `podia` links no MPI (it starts in milliseconds); `podia-mpi` is the same command with MPI.
/// Started by an MPI launcher, `podia` becomes `podia-mpi` (exec, same arguments) when that is
/// installed beside it; PODIA_MPI=0 keeps it one process, as before.
void become_podia_mpi(char** argv) {
  if (podia::Distributed::enabled()) return;  // this is podia-mpi
  const char* f = std::getenv("PODIA_MPI");
  if (f && std::strcmp(f, "0") == 0) return;
  bool launched = f && std::strcmp(f, "1") == 0;
  long tasks = 1;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) launched = true;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"})
    if (const char* x = std::getenv(v)) tasks = std::max(tasks, std::strtol(x, nullptr, 10));
  if (!launched && tasks <= 1) return;
  std::error_code ec;
  const auto mpi = std::filesystem::canonical("/proc/self/exe", ec).parent_path() / "podia-mpi";
  if (!ec && access(mpi.c_str(), X_OK) == 0) {
    execv(mpi.c_str(), argv);
    std::fprintf(stderr, "podia: error: %s: %s\n", mpi.c_str(), std::strerror(errno));
    std::exit(2);
  }
  if (tasks > 1) {  // each task would write the whole sweep
    std::fprintf(stderr,
                 "podia: error: started as %ld tasks, but MPI runs are podia-mpi's, and it is not installed "
                 "beside %s (package podia-mpi; or run one task)\n",
                 tasks, argv[0]);
    std::exit(2);
  }
}

}  // namespace

/// Under mpirun/srun every rank runs this; `podia sweep` spreads its runs across them.
int main(int argc, char** argv) {
  become_podia_mpi(argv);
  podia::io::install_signal_cleanup();  // SIGINT/SIGTERM: remove temporaries and locks, then die of the
                                        // signal
  try {
    podia::mpi_init(&argc, &argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "podia: error: %s\n", e.what());
    return 2;
  }
  int rc = podia_main(argc, argv);
  // what was printed must have been written, too (a full disk under a redirected stdout)
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "podia: error: standard output: write failed: %s\n", std::strerror(errno));
    if (rc == 0) rc = 1;
  }
  return podia::mpi_finalize(rc);  // a failed rank aborts the whole job
}
