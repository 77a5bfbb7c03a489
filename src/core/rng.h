#pragma once
// A seeded, platform-independent random generator (xoshiro256**, seeded through splitmix64).
// std:: distributions differ between standard libraries, so the draws below are written out.
#include <cstdint>
#include <vector>

namespace pr {

inline constexpr std::uint64_t kDefaultSeed = 13;  // the paper's runtime seed

class Rng {
 public:
  explicit Rng(std::uint64_t seed = kDefaultSeed);
  std::uint64_t next_u64();
  double uniform();                      // [0, 1), 53 random bits
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // standard normal (Box–Muller, no cached pair)
  std::uint64_t below(std::uint64_t n);  // uniform integer in [0, n), unbiased (rejection)
  int rademacher();                      // ±1 with probability ½ each
  // Derive an independent stream, e.g. one per shape, so results do not depend on scheduling.
  Rng split(std::uint64_t stream) const;

 private:
  std::uint64_t s_[4];
};

// Fisher–Yates shuffle of 0..n-1 with the given generator.
std::vector<int> random_permutation(int n, Rng& rng);

}  // namespace pr
