#include "diagnostics/persistence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/errors.h"
#include "core/union_find.h"

namespace pr {

std::vector<PersistencePair> zero_dimensional_persistence(const EdgeGraph& graph, const Vec& values) {
  const int n = graph.num_vertices();
  if (values.size() != n)
    throw InvalidInputError("zero_dimensional_persistence: " + std::to_string(values.size()) +
                            " values for " + std::to_string(n) + " vertices");
  if (!values.allFinite()) throw InvalidInputError("zero_dimensional_persistence: values contain NaN or Inf");
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return values(a) < values(b); });
  std::vector<int> rank(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) rank[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;

  // The root of each component is its oldest vertex (lowest rank), so the root carries the birth.
  UnionFind components(n);
  std::vector<char> present(static_cast<std::size_t>(n), 0);
  std::vector<PersistencePair> pairs;
  for (const int v : order) {
    present[static_cast<std::size_t>(v)] = 1;
    for (int e = graph.offsets[static_cast<std::size_t>(v)];
         e < graph.offsets[static_cast<std::size_t>(v) + 1]; ++e) {
      const int u = graph.neighbors[static_cast<std::size_t>(e)];
      if (!present[static_cast<std::size_t>(u)]) continue;
      int a = components.find(u), b = components.find(v);
      if (a == b) continue;
      if (rank[static_cast<std::size_t>(a)] > rank[static_cast<std::size_t>(b)])
        std::swap(a, b);                        // a is older
      pairs.push_back({values(b), values(v)});  // the younger component dies when v joins them
      components.attach(b, a);
    }
  }
  for (int v = 0; v < n; ++v)
    if (components.find(v) == v) pairs.push_back({values(v), std::numeric_limits<double>::infinity()});
  return pairs;
}

double total_persistence(const std::vector<PersistencePair>& pairs) {
  double total = 0;
  for (const auto& p : pairs)
    if (std::isfinite(p.death)) total += p.death - p.birth;
  return total;
}

}  // namespace pr
