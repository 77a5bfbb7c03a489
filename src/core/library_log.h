#pragma once
// Messages of the third-party libraries that log through glog (Ceres's solvers): kept off the
// terminal and counted, so that a run record can say what was logged instead of the user's
// terminal filling with "Trying to extract roots from a constant polynomial" mid-table.
#include <string>
#include <vector>

namespace pr {

// Initialises glog once per process (idempotent, thread-safe; every entry point and every Ceres
// caller calls it first): no log files, nothing on stderr below FATAL, and every WARNING or ERROR
// message counted by severity, source line and text.
void init_library_logging();

struct LibraryLogEntry {
  std::string severity;  // "WARNING" or "ERROR"
  std::string where;     // glog's base file name and line, e.g. "polynomial.cc:98"
  std::string message;
  long count = 0;
};
// Every message counted so far in this process, in first-seen order. At most kMaxLibraryLogEntries
// distinct messages are kept; later distinct ones are counted in one entry with where = "(other)".
std::vector<LibraryLogEntry> library_log();
inline constexpr std::size_t kMaxLibraryLogEntries = 64;

}  // namespace pr
