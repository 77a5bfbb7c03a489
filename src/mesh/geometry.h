#pragma once
// Elementary measurements and normalisation of a TriMesh.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/trimesh.h"

namespace pr {

Eigen::VectorXd face_areas(const TriMesh& mesh);  // #F, non-negative
double surface_area(const TriMesh& mesh);
Eigen::RowVector3d area_weighted_centroid(const TriMesh& mesh);
double mean_edge_length(const TriMesh& mesh);        // each undirected edge once
Eigen::MatrixX2i unique_edges(const TriMesh& mesh);  // #E×2, (min, max), sorted
// Component id per vertex (0..count-1, numbered by smallest vertex index), via shared faces.
std::vector<int> connected_components(const TriMesh& mesh, int* count = nullptr);

// Paper, Notation: "meshes are area-normalized by the benchmark preprocessing code".
// Translate the area-weighted centroid to the origin and scale to total area 1.
void center_and_normalize_area(TriMesh& mesh);

// Keep only the listed vertices (in the given order) and the faces whose corners all survive.
TriMesh submesh(const TriMesh& mesh, const std::vector<int>& kept_vertices);

// Canonical content hash of (V, F): SHA-256 of the dimensions, the little-endian doubles of V
// (row-major) and the int32 indices of F. Equal meshes hash equal on every run and platform.
std::string mesh_hash(const TriMesh& mesh);

}  // namespace pr
