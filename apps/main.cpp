/// podia's `main`: the signal clean-up and MPI around the command line of apps/podia.cpp
/// (podia_main, which the fuzz test, tests/fuzz/, calls in forked children).
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "apps/cli.hpp"
#include "ensemble/distributed.hpp"
#include "io/io.hpp"

/// Under mpirun/srun every rank runs this; `podia sweep` spreads its runs across them.
int main(int argc, char** argv) {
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
