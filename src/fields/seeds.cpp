#include "fields/seeds.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>

#include "core/errors.h"
#include "core/rng.h"

namespace pr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Vertex indices sorted by (x, y, z); the index only separates exact duplicates. Scanning in this
// order and keeping the first strict maximum is the lexicographic tie-break of seeds.h.
std::vector<int> lexicographic_order(const TriMesh& mesh) {
  std::vector<int> order(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (int c = 0; c < 3; ++c) {
      if (mesh.V(a, c) != mesh.V(b, c)) return mesh.V(a, c) < mesh.V(b, c);
    }
    return a < b;
  });
  return order;
}

// Largest distance among vertices not yet chosen; first in lexicographic order on ties.
// With `finite_only`, unreachable (+inf) vertices are skipped (used by the double sweep).
int argmax_lexicographic(const Vec& distance, const std::vector<int>& lex_order,
                         const std::vector<char>& excluded, bool finite_only) {
  int best = -1;
  double best_distance = -kInf;
  for (const int v : lex_order) {
    if (excluded[static_cast<std::size_t>(v)]) continue;
    const double d = distance(v);
    if (finite_only && !std::isfinite(d)) continue;
    if (best < 0 || d > best_distance) {
      best = v;
      best_distance = d;
    }
  }
  return best;
}

// Dijkstra that only lowers `distance`: sources start at 0 and a vertex is expanded only where
// the new path is strictly shorter than its current value. Starting from +inf this is the plain
// multi-source Dijkstra; starting from earlier results it yields min(old, new) exactly, which
// makes incremental FPS cost only the region the new seed wins.
void lower_distances(const EdgeGraph& graph, const std::vector<int>& sources, Vec& distance) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (const int s : sources) {
    distance(s) = 0.0;
    queue.emplace(0.0, s);
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance(u)) continue;  // stale entry
    for (int e = graph.offsets[static_cast<std::size_t>(u)];
         e < graph.offsets[static_cast<std::size_t>(u) + 1]; ++e) {
      const int v = graph.neighbors[static_cast<std::size_t>(e)];
      const double candidate = d + graph.lengths[static_cast<std::size_t>(e)];
      if (candidate < distance(v)) {
        distance(v) = candidate;
        queue.emplace(candidate, v);
      }
    }
  }
}

void check_graph(const EdgeGraph& graph, int num_vertices, const char* caller) {
  if (graph.offsets.empty() || graph.num_vertices() != num_vertices ||
      graph.neighbors.size() != graph.lengths.size() ||
      static_cast<std::size_t>(graph.offsets.back()) != graph.neighbors.size()) {
    throw InvalidInputError(std::string(caller) + ": edge graph does not match the mesh (" +
                            std::to_string(graph.num_vertices()) + " graph vertices, " +
                            std::to_string(num_vertices) + " mesh vertices)");
  }
}

Vec euclidean_distances_to(const TriMesh& mesh, int seed) {
  return (mesh.V.rowwise() - mesh.V.row(seed)).rowwise().norm();
}

}  // namespace

std::string to_string(SeedMode mode) {
  switch (mode) {
    case SeedMode::euclidean_deterministic:
      return "euclidean_deterministic";
    case SeedMode::geodesic_deterministic:
      return "geodesic_deterministic";
    case SeedMode::euclidean_random:
      return "euclidean_random";
  }
  return "unknown";
}

SeedMode seed_mode_from_string(const std::string& name) {
  for (const SeedMode mode :
       {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic, SeedMode::euclidean_random}) {
    if (to_string(mode) == name) return mode;
  }
  throw InvalidInputError("seed mode '" + name +
                          "': expected euclidean_deterministic, geodesic_deterministic or euclidean_random");
}

Vec dijkstra_distances(const EdgeGraph& graph, const std::vector<int>& sources) {
  const int n = graph.num_vertices();
  for (const int s : sources) {
    if (s < 0 || s >= n) {
      throw InvalidInputError("dijkstra_distances: source " + std::to_string(s) + " outside [0, " +
                              std::to_string(n) + ")");
    }
  }
  Vec distance = Vec::Constant(std::max(n, 0), kInf);
  lower_distances(graph, sources, distance);
  return distance;
}

std::vector<int> farthest_point_seeds(const TriMesh& mesh, const EdgeGraph& graph, int k, SeedMode mode,
                                      std::uint64_t random_seed) {
  const int n = mesh.num_vertices();
  if (k < 1 || k > n) {
    throw InvalidInputError("farthest_point_seeds: seed count " + std::to_string(k) + " outside [1, " +
                            std::to_string(n) + "] (number of vertices)");
  }
  const bool geodesic = mode == SeedMode::geodesic_deterministic;
  if (geodesic) check_graph(graph, n, "farthest_point_seeds");

  const std::vector<int> lex_order = lexicographic_order(mesh);
  std::vector<char> chosen(static_cast<std::size_t>(n), 0);
  const std::vector<char> none(static_cast<std::size_t>(n), 0);

  int first = -1;
  switch (mode) {
    case SeedMode::euclidean_deterministic: {
      // Summed in lexicographic order so the centroid, hence the seed, ignores vertex numbering.
      Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
      for (const int v : lex_order) centroid += mesh.V.row(v);
      centroid /= static_cast<double>(n);
      const Vec to_centroid = (mesh.V.rowwise() - centroid).rowwise().norm();
      first = argmax_lexicographic(to_centroid, lex_order, none, false);
      break;
    }
    case SeedMode::geodesic_deterministic: {
      // Double sweep: lexicographically smallest vertex → farthest a → farthest from a.
      const int start = lex_order.front();
      const int a = argmax_lexicographic(dijkstra_distances(graph, {start}), lex_order, none, true);
      first = argmax_lexicographic(dijkstra_distances(graph, {a}), lex_order, none, true);
      break;
    }
    case SeedMode::euclidean_random: {
      Rng rng(random_seed);
      first = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
      break;
    }
  }

  std::vector<int> seeds{first};
  chosen[static_cast<std::size_t>(first)] = 1;
  Vec nearest_seed_distance;
  if (geodesic) {
    nearest_seed_distance = dijkstra_distances(graph, {first});
  } else {
    nearest_seed_distance = euclidean_distances_to(mesh, first);
  }
  while (static_cast<int>(seeds.size()) < k) {
    const int next = argmax_lexicographic(nearest_seed_distance, lex_order, chosen, false);
    seeds.push_back(next);
    chosen[static_cast<std::size_t>(next)] = 1;
    if (geodesic) {
      lower_distances(graph, {next}, nearest_seed_distance);
    } else {
      nearest_seed_distance = nearest_seed_distance.cwiseMin(euclidean_distances_to(mesh, next));
    }
  }
  return seeds;
}

}  // namespace pr
