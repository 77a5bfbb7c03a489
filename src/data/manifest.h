#pragma once
// Dataset manifests (YAML): one entry per processed shape, with checksum, label and split.
// Layout on disk:   <dataset dir>/manifest.yaml, <dataset dir>/meshes/<id>.off,
//                   optional per-vertex files <dataset dir>/gt/<id>.txt and side/<id>.txt.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh/trimesh.h"

namespace pr {

struct ShapeEntry {
  std::string id;             // unique within the dataset, e.g. "tr_reg_042"
  std::string file;           // processed OFF, relative to the manifest folder
  std::string label;          // class or subject name (retrieval label)
  std::string split = "all";  // "fit" / "eval" / "all"
  std::string sha256;         // of the processed file's bytes
  int vertices = 0;
  int faces = 0;
  // Optional per-vertex ground truth: one integer per line, the index of the corresponding
  // vertex on the dataset's reference shape (`Manifest::reference_id`); -1 = no correspondence.
  std::string correspondence_file;
  // Optional per-vertex left/right side label: one integer per line in {-1, 0, +1}
  // (0 = near the median plane).
  std::string side_file;
  std::string source;  // raw file it was prepared from (informational)
};

struct Manifest {
  std::string name;  // e.g. "faust_reg", "synth_tosca"
  std::string description;
  std::string label_kind;  // "subject", "class", ...
  bool synthetic = false;  // built-in benchmark: no published value applies
  // Which of the paper's datasets this is (faust_reg, tosca, kids, shrec20b, scape), written by
  // `data prepare <that dataset>` only; "" for imported, remeshed and synthetic sets. `verify`
  // compares a published cell only when its column holds the paper's own dataset.
  std::string paper_dataset;
  std::string reference_id;    // shape whose vertices the correspondence files index into
  std::string reference_file;  // reference mesh (OFF) if it is not one of the shapes
  std::string generator;       // program + version + options that produced the files
  std::vector<ShapeEntry> shapes;
  std::filesystem::path folder;  // set by read_manifest; not written
  // Shapes left out by drop_shapes (`--skip-bad`): "shapes[i] '<id>': <problem>"; not written.
  std::vector<std::string> skipped;

  std::filesystem::path mesh_path(const ShapeEntry& shape) const { return folder / shape.file; }
  // Integer labels 0..C-1, numbered by sorted unique label string.
  std::vector<int> label_indices() const;
  int num_classes() const;
};

// Throws DatasetError naming the file on a missing file or a malformed entry
// ("<path>: shapes[3]: missing key 'sha256'").
Manifest read_manifest(const std::filesystem::path& manifest_path);
void write_manifest(const std::filesystem::path& manifest_path, const Manifest& manifest);  // atomic

// One unusable entry found by check_manifest_files: its index and the one-line reason, which names
// the file ("<file>: missing (shapes[3] 'cat0' of <manifest>)").
struct ManifestProblem {
  std::size_t index = 0;
  std::string message;
};
// Checks every entry's files before anything is computed on the dataset: the mesh exists, is a
// regular file and matches its sha256; a listed correspondence or side file exists and is a
// regular file. Returns every problem (in manifest order), not only the first. Parallel over shapes.
std::vector<ManifestProblem> check_manifest_files(const Manifest& manifest);
// Removes the listed entries (`--skip-bad`), keeping the others in order; each removal is noted in
// manifest.skipped.
void drop_shapes(Manifest& manifest, const std::vector<ManifestProblem>& problems);

// Loads shape i (validated, see mesh/validate.h). Verifies the file's checksum first and throws
// DatasetError("<file>: checksum mismatch: manifest says ..., file has ...").
TriMesh load_shape(const Manifest& manifest, std::size_t index);
// Per-vertex integer file (correspondence / side), checked against the expected length.
std::vector<int> read_vertex_ints(const std::filesystem::path& path, int expected_count);
void write_vertex_ints(const std::filesystem::path& path, const std::vector<int>& values);  // atomic

}  // namespace pr
