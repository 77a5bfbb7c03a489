#pragma once
// Mesh files through OpenMesh's readers (OFF, PLY, OBJ), collected as raw vertex/face lists so
// that validation sees the file as written (OpenMesh's own kernel would silently drop
// non-manifold faces). Reading does not validate; use load_mesh() for that.
// OpenMesh 9.0 parses coordinates as float and reports success on tokens it cannot parse
// ("nan", comment lines), so ASCII files (and binary PLY doubles) are re-read independently,
// checked against OpenMesh's records, and kept in full double precision: write_off() followed by
// read_mesh() is bitwise exact. Safe to call from several threads (OpenMesh calls serialised).
#include <filesystem>

#include "mesh/trimesh.h"
#include "mesh/validate.h"

namespace pr {

// Throws MeshError("<path>: <reason>") when the file is missing, empty, has an unsupported
// extension, cannot be parsed, disagrees with what OpenMesh read, or has no faces. Polygons with
// more than 3 corners are fan-triangulated around their first corner (face numbers in later
// validation messages count triangles).
TriMesh read_mesh(const std::filesystem::path& path);

// Read + validate + clean (see validate.h). The report's warnings are also logged.
TriMesh load_mesh(const std::filesystem::path& path, const ValidationOptions& options = {},
                  ValidationReport* report = nullptr);

// ASCII OFF with 17 significant digits (round-trips doubles exactly), written atomically.
void write_off(const std::filesystem::path& path, const TriMesh& mesh);

}  // namespace pr
