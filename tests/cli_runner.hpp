// Shared by the planner and bench tests: runs build/bin/graspsynth and captures its exit code,
// stdout and stderr; tells whether the tests run under the sanitizers.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace graspsynth::testing {

/// scripts/test.sh sets GRASPSYNTH_SANITIZED=1 for the ASan + UBSan run (~10x slower).
inline bool sanitized() { return std::getenv("GRASPSYNTH_SANITIZED") != nullptr; }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

/// `graspsynth ARGS` (a shell command line) with its streams captured in files under scratch_dir.
inline CliResult runGraspsynth(const std::string& args, const std::string& scratch_dir) {
  const std::string out = scratch_dir + "/cli_stdout", err = scratch_dir + "/cli_stderr";
  const std::string cmd =
      std::string(GRASPSYNTH_BINARY_DIR) + "/bin/graspsynth " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace graspsynth::testing
