// Tests of src/core: the glog capture of third-party library messages.
#include <doctest/doctest.h>

#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/library_log.h"

namespace {

// Runs `body` with the process's stderr (fd 2) redirected to a file; returns what was written.
template <typename Body>
std::string captured_stderr(Body body) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("pr_core_test_stderr." + std::to_string(::getpid()));
  std::fflush(stderr);
  const int saved = ::dup(2);
  FILE* sink = std::fopen(file.c_str(), "w");
  REQUIRE(sink != nullptr);
  ::dup2(::fileno(sink), 2);
  body();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(sink);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(file);
  return text.str();
}

long count_of(const std::string& message) {
  for (const pr::LibraryLogEntry& entry : pr::library_log())
    if (entry.message == message) return entry.count;
  return 0;
}

}  // namespace

TEST_CASE("glog warnings are counted by message, never printed, and glog is initialised once") {
  pr::init_library_logging();
  pr::init_library_logging();  // idempotent
  CHECK(google::IsGoogleLoggingInitialized());
  const std::string printed = captured_stderr([] {
    for (int i = 0; i < 3; ++i) LOG(WARNING) << "Trying to extract roots from a constant polynomial.";
    LOG(ERROR) << "a solver error";
    LOG(INFO) << "an info line";
  });
  CHECK(printed.empty());
  CHECK(count_of("Trying to extract roots from a constant polynomial.") == 3);
  CHECK(count_of("a solver error") == 1);
  CHECK(count_of("an info line") == 0);  // below WARNING: neither printed nor kept
  bool found = false;
  for (const pr::LibraryLogEntry& entry : pr::library_log())
    if (entry.message == "a solver error") {
      found = true;
      CHECK(entry.severity == "ERROR");
      CHECK(entry.where.find("core_test.cpp:") == 0);
    }
  CHECK(found);
}

TEST_CASE("distinct library messages beyond the cap are counted in one entry") {
  pr::init_library_logging();
  for (std::size_t i = 0; i < 2 * pr::kMaxLibraryLogEntries; ++i) LOG(WARNING) << "distinct message " << i;
  const auto entries = pr::library_log();
  CHECK(entries.size() <= pr::kMaxLibraryLogEntries);
  CHECK(entries.back().where == "(other)");
  CHECK(entries.back().count > 0);
}
