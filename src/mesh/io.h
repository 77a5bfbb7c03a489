#pragma once
// Mesh files through OpenMesh's readers (OFF, PLY, OBJ), collected as raw vertex/face lists so
// that validation sees the file as written (OpenMesh's own kernel would silently drop
// non-manifold faces). Reading does not validate; use load_mesh() for that.
#include <filesystem>

#include "mesh/trimesh.h"
#include "mesh/validate.h"

namespace pr {

// Throws MeshError("<path>: <reason>") when the file is missing, unreadable or not triangles
// (polygons with more than 3 corners are fan-triangulated, which OpenMesh does too).
TriMesh read_mesh(const std::filesystem::path& path);

// Read + validate + clean (see validate.h). The report's warnings are also logged.
TriMesh load_mesh(const std::filesystem::path& path, const ValidationOptions& options = {},
                  ValidationReport* report = nullptr);

// ASCII OFF with 17 significant digits (round-trips doubles exactly), written atomically.
void write_off(const std::filesystem::path& path, const TriMesh& mesh);

}  // namespace pr
