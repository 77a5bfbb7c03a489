#include "core/progress.h"

#include <fmt/core.h>

#include <cstdio>

#include "core/log.h"

namespace pr {
namespace {
std::atomic<bool> g_quiet{false};
std::mutex g_stderr_mutex;
}  // namespace

void set_quiet(bool quiet) { g_quiet = quiet; }
bool is_quiet() { return g_quiet; }

void log_info(const std::string& line) {
  if (g_quiet) return;
  std::lock_guard lock(g_stderr_mutex);
  std::fprintf(stderr, "%s\n", line.c_str());
}

void log_warning(const std::string& line) {
  if (g_quiet) return;
  std::lock_guard lock(g_stderr_mutex);
  std::fprintf(stderr, "warning: %s\n", line.c_str());
}

void log_error(const std::string& line) {
  std::lock_guard lock(g_stderr_mutex);
  std::fprintf(stderr, "paper_repro: error: %s\n", line.c_str());
}

Progress::Progress(std::string stage, std::size_t total, std::string unit)
    : stage_(std::move(stage)),
      unit_(std::move(unit)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { print(done_.load(), true); }

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::tick(std::size_t count) {
  const std::size_t done = done_.fetch_add(count) + count;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || done >= total_) return;
  if (now - last_print_ < std::chrono::seconds(2)) return;
  last_print_ = now;
  print(done, false);
}

void Progress::print(std::size_t done, bool final) {
  if (g_quiet) return;
  const double elapsed = elapsed_seconds();
  std::string line = fmt::format("[{}] {}/{} {}, {:.1f} s", stage_, done, total_, unit_, elapsed);
  if (!final && done > 0 && done < total_) {
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total_ - done);
    line += fmt::format(", ETA {:.1f} s", eta);
  } else if (final) {
    line += done >= total_ ? ", done" : ", stopped";
  }
  std::lock_guard lock(g_stderr_mutex);
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace pr
