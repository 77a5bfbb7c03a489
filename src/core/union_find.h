#pragma once
// Disjoint sets over 0..n-1 with path halving: mesh components, pinch-point fans, 0-D persistence.
#include <numeric>
#include <vector>

namespace pr {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int find(int x) {
    while (parent_[index(x)] != x) {
      parent_[index(x)] = parent_[index(parent_[index(x)])];
      x = parent_[index(x)];
    }
    return x;
  }
  // Merges the sets of a and b under the smaller root, so roots do not depend on the call order of
  // equal unions; returns false if they were already one set.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a > b) std::swap(a, b);
    parent_[index(b)] = a;
    return true;
  }
  // Hangs the root `child` under the root `root` (callers with their own merge rule, e.g. the elder
  // rule of persistence, which keeps the older component's root).
  void attach(int child, int root) { parent_[index(child)] = root; }
  int size() const { return static_cast<int>(parent_.size()); }

 private:
  static std::size_t index(int x) { return static_cast<std::size_t>(x); }
  std::vector<int> parent_;
};

}  // namespace pr
