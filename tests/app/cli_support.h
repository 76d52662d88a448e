// tests/app/cli_support.h: what the end-to-end tests of the flythrough executable share: a
// scratch directory per test, and running the binary (FLYTHROUGH_EXE) with its output captured.
#pragma once

#include "tests/scratch.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cli_support {

namespace fs = std::filesystem;

struct Result {
  int code = -1;  // exit code; -1 when the process did not exit normally
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `s` as one single-quoted shell word.
inline std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// A fixture with a fresh scratch directory dir_ per test (see tests/scratch.h).
class CliTest : public test_support::ScratchDirTest {
 protected:
  explicit CliTest(std::string prefix) : ScratchDirTest(std::move(prefix)) {}

  // Runs a bash command line in dir_ with $F naming the binary; stdin is /dev/null.
  Result sh(const std::string& line) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "F=" + shell_quote(FLYTHROUGH_EXE) + "; export F; cd " + shell_quote(dir_.string()) + " && { " + line +
                            " ; } >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
    const int status = std::system(("bash -c " + shell_quote(cmd)).c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  // `flythrough ARGS` (shell words) in dir_.
  Result run(const std::string& args) const { return sh("\"$F\" " + args); }
};

}  // namespace cli_support
