#pragma once
// Paper, "Seed Selection": three regimes.
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/trimesh.h"
#include "operators/laplacian.h"

namespace pr {

enum class SeedMode {
  euclidean_deterministic,  // first seed farthest from the vertex centroid, then Euclidean FPS
  geodesic_deterministic,   // FPS on the edge graph, first seed from a double sweep
  euclidean_random,         // first seed drawn with the given random seed, then Euclidean FPS
};

std::string to_string(SeedMode mode);
SeedMode seed_mode_from_string(const std::string& name);  // throws InvalidInputError

// k distinct vertex indices. Ties at every step are broken by coordinate-lexicographic order
// (smaller x, then y, then z), so the deterministic modes do not depend on vertex numbering.
// The double sweep starts at the lexicographically smallest vertex, goes to the graph-farthest
// vertex a, then to the vertex b farthest from a; b is the first seed.
std::vector<int> farthest_point_seeds(const TriMesh& mesh, const EdgeGraph& graph, int k, SeedMode mode,
                                      std::uint64_t random_seed = 13);

// Multi-source Dijkstra distances along mesh edges (#V; +inf where unreachable).
Vec dijkstra_distances(const EdgeGraph& graph, const std::vector<int>& sources);

}  // namespace pr
