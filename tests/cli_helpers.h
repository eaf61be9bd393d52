// Running the `spatialcot` command line from tests, and reading what it wrote: one copy for every
// test executable that checks the CLI (SPATIALCOT_BIN_DIR is set by tests/CMakeLists.txt).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace spatialcot::test {

/// The path of the built `spatialcot` binary.
inline std::string CliBinary() { return SPATIALCOT_BIN_DIR "/spatialcot"; }

/// Runs `spatialcot ARGS` with stdout and stderr to `out` (discarded when empty); its exit code,
/// -1 when it did not exit normally.
inline int RunCli(const std::string& args, const std::filesystem::path& out = {}) {
  const std::string sink = out.empty() ? std::string("/dev/null") : out.string();
  const std::string cmd = CliBinary() + " " + args + " >" + sink + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// A file's bytes ("" when it cannot be read).
inline std::string Bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace spatialcot::test
