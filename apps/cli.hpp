#pragma once
/// The command line as a function: apps/main.cpp wraps it in signal clean-up and MPI, and the
/// fuzz test (tests/fuzz/fuzz_cli.cpp) calls it in forked children, without loading a process
/// each time.

/// Parses argv and runs the command: 0 on success, 1 when it failed, 2 when it was refused (a
/// one-line "podia: error:" on stderr for both). Does not flush stdout.
int podia_main(int argc, char** argv);
