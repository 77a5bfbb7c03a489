#pragma once
// 0-dimensional persistent homology of a vertex function on a graph (tab:ph-diagnostic): the
// sublevel-set filtration f⁻¹(−∞, a] grown vertex by vertex, components merged by union–find.
#include <vector>

#include "core/types.h"
#include "operators/laplacian.h"

namespace pr {

struct PersistencePair {
  double birth = 0, death = 0;  // death = +inf for the essential class of each component
};

// Elder rule: when an edge joins two components at value a = max(f(u), f(v)), the component with
// the later (higher) birth dies at a; ties in birth are broken by the lower vertex index (older).
// Vertices enter in ascending f, ties by index. Pairs with death == birth (zero persistence) are
// kept. One essential pair (death = inf) per connected component. Throws InvalidInputError if
// values.size() differs from the graph's vertex count or a value is not finite.
std::vector<PersistencePair> zero_dimensional_persistence(const EdgeGraph& graph, const Vec& values);

// Σ (death − birth) over the finite pairs (the essential classes are excluded).
double total_persistence(const std::vector<PersistencePair>& pairs);

}  // namespace pr
