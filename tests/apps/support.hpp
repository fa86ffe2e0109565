#pragma once
// Test support for the command-line tests (tests/apps/*_cli_test.cpp): the podia binary this
// build made, scratch folders, running podia and reading what it wrote.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace podia::test {

namespace fs = std::filesystem;

/// The `podia` this build made.
inline const std::string podia_bin = std::string(PODIA_BINARY_DIR) + "/apps/podia";

/// A fresh scratch folder for one test, removed at the end; `suite` keeps test files apart.
struct Scratch {
  fs::path root;
  Scratch(const std::string& suite, const std::string& name) {
    root = fs::temp_directory_path() / ("podia_" + suite + "_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Scratch() { fs::remove_all(root); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

/// Runs `podia ARGS` with stdout and stderr to files; returns the exit code (-1 if killed).
inline int run_podia(const std::string& args, const fs::path& out, const fs::path& err) {
  const std::string cmd = "'" + podia_bin + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs `podia ARGS`, stdout dropped and stderr to a file; returns the exit code.
inline int run_podia(const std::string& args, const fs::path& err) {
  return run_podia(args, "/dev/null", err);
}

/// A whole file as bytes ("" if it cannot be read).
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace podia::test
