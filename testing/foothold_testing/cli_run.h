#pragma once
/// @file
/// Runs the built `foothold` program (FOOTHOLD_CLI, a compile definition of every test) from a
/// test and captures its exit status, stdout and stderr.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "foothold_testing/scratch_dir.h"

namespace foothold::testing {

/// What one run of the CLI gave.
struct CliRun {
  int status = -1;  ///< Exit status; -1 when the program did not exit normally.
  std::string out;  ///< Standard output.
  std::string err;  ///< Standard error.
};

/// Runs `foothold ARGS` through the shell, with the environment assignments `env` (e.g.
/// "FOOTHOLD_PROGRESS=1", shell syntax) added to the program's environment. stderr goes to a file
/// in the process's scratch folder (ScratchDir, removed when the process exits), named by a
/// counter.
inline CliRun RunCli(const std::string& args, const std::string& env = "") {
  static int counter = 0;
  const std::string err_path =
      ScratchPath("foothold_cli_stderr_" + std::to_string(++counter) + ".txt");
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + "'" + FOOTHOLD_CLI + "' " +
                          args + " 2>'" + err_path + "'";
  CliRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) run.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (FILE* f = fopen(err_path.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) run.err.append(buf.data(), n);
    fclose(f);
  }
  std::remove(err_path.c_str());
  return run;
}

}  // namespace foothold::testing
