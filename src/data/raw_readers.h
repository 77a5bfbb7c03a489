#pragma once
// Readers of the providers' raw files that `data prepare` converts, exposed for tests and the
// fuzz targets. Every malformed input is a DatasetError naming the file and, for text, the line.
#include <filesystem>
#include <vector>

#include "mesh/trimesh.h"

namespace pr {

// TOSCA's ASCII release: `.vert` (x y z per line) and `.tri` (1-based i j k per line).
TriMesh read_tosca_ascii(const std::filesystem::path& vert_path, const std::filesystem::path& tri_path);

// TOSCA's MATLAB release: a struct `surface` (or the first struct with TRIV) with X, Y, Z, TRIV.
TriMesh read_tosca_mat(const std::filesystem::path& path);

// A `.vts` file: one 1-based index into the raw mesh (of raw_vertex_count vertices) per line.
// Returns 0-based indices; mesh_path only names the mesh in errors.
std::vector<int> read_vts(const std::filesystem::path& path, int raw_vertex_count,
                          const std::filesystem::path& mesh_path);

}  // namespace pr
