#pragma once
// Discrete Laplace–Beltrami operators (docs/methods.md#laplacian-and-mass): L is the PSD cotangent
// *stiffness* matrix, the eigenproblem is L φ = λ M φ.
#include <vector>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

// #V×#V, symmetric positive semidefinite, rows sum to 0:
// L_ij = −½(cot α_ij + cot β_ij) for each edge ij, L_ii = −Σ_j L_ij. (libigl's cotmatrix is −L.)
SparseMatrix cotan_stiffness(const TriMesh& mesh);

enum class MassType {
  barycentric,  // A_f/3 per corner (pyFM dia_area_mat, geometry-central, CGAL)
  voronoi,      // Meyer et al. mixed Voronoi areas (libigl DEFAULT)
};

// Diagonal of the lumped mass matrix M (#V, strictly positive on a valid mesh; sums to the area).
Vec lumped_mass(const TriMesh& mesh, MassType type = MassType::barycentric);

// Undirected edge graph in CSR form with Euclidean edge lengths (for Dijkstra, FPS, persistence).
struct EdgeGraph {
  std::vector<int> offsets;     // #V+1
  std::vector<int> neighbors;   // neighbours of v are neighbors[offsets[v] .. offsets[v+1])
  std::vector<double> lengths;  // parallel to neighbors
  int num_vertices() const { return static_cast<int>(offsets.size()) - 1; }
};
EdgeGraph edge_graph(const TriMesh& mesh);

}  // namespace pr
