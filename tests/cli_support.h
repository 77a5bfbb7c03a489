#pragma once
// Runs the paper_repro program as a user does, for the program-level tests (cli_test.cpp,
// faults_test.cpp); PR_CLI_PATH is set by tests/CMakeLists.txt.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pr::test {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

// `environment` is prepended to the command line ("NAME=value ").
inline Outcome run(const std::string& arguments, const std::string& environment = "") {
  const std::string command = environment + std::string(PR_CLI_PATH) + " " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) outcome.output += buffer.data();
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace pr::test
