#pragma once
// Progress and warnings go to stderr; results go to files and stdout. --quiet silences progress and
// informational lines, never errors.
#include <string>

namespace pr {

void set_quiet(bool quiet);
bool is_quiet();
void log_info(const std::string& line);     // suppressed by --quiet
void log_warning(const std::string& line);  // "warning: ..." (suppressed by --quiet)
void log_error(const std::string& line);    // "paper_repro: error: ..." (never suppressed)

}  // namespace pr
