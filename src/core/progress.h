#pragma once
// One line per stage with counts and ETA, e.g.
//   [descriptors:dgm synthetic_tosca] 40/80 shapes, 3.1 s elapsed, ETA 3.0 s
// Thread-safe: tick() may be called from worker threads. Lines are throttled to one every
// two seconds plus the final one, and vanish under --quiet.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace pr {

class Progress {
 public:
  Progress(std::string stage, std::size_t total, std::string unit = "items");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void tick(std::size_t count = 1);
  double elapsed_seconds() const;

 private:
  void print(std::size_t done, bool final);
  std::string stage_;
  std::string unit_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::mutex mutex_;
};

}  // namespace pr
