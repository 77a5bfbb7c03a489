#pragma once
// Dataset preparation from the user's own download (raw datasets are never bundled).
// Paper, Data availability: "reading the original meshes, converting them to a common OFF
// representation, centering and area-normalizing the surface, assigning shape identifier, label,
// and split metadata, and writing the manifests consumed by descriptor extraction."
//
// Every preparer writes <data_root>/<name>/{meshes/<id>.off, gt/<id>.txt (when the download has
// ground truth), vts/<id>.txt (remeshed variants only), manifest.yaml}: each raw
// mesh is read, validated (largest component kept, warnings logged), centred and scaled to area 1,
// written as OFF and checksummed. The manifest is written last and atomically, so an interrupted
// run never leaves a manifest pointing at missing or half-written files.
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/trimesh.h"
#include "mesh/validate.h"

namespace pr {

struct Manifest;
struct ShapeEntry;

struct PrepareOptions {
  std::filesystem::path data_root;  // output root; the dataset goes to <data_root>/<name>/
  // false: an existing <data_root>/<name>/manifest.yaml is kept and its path returned as is.
  bool overwrite = false;
};

// One mesh as every preparer (and `describe`, `match`, the Python module) processes it: validated
// with the largest component kept (warnings logged; bad meshes are MeshError naming `source`),
// then, with `normalize`, centred and scaled to unit area. raw_index[v] is the input vertex of
// processed vertex v (ascending; the identity when validation removed nothing).
struct PreparedMesh {
  TriMesh mesh;
  std::vector<int> raw_index;
  int raw_vertex_count = 0;
  ValidationReport report;
  bool removed_vertices() const { return mesh.num_vertices() != raw_vertex_count; }
};
PreparedMesh prepare_mesh(TriMesh raw, const std::string& source, bool normalize = true);
// read_mesh (OFF/PLY/OBJ) + prepare_mesh.
PreparedMesh prepare_mesh_file(const std::filesystem::path& path, bool normalize = true);

// $PAPER_REPRO_DATA if set and non-empty, else "./data" (relative to the working directory).
// Raw downloads are expected (by convention, e.g. for dataset_status) under <root>/raw/<name>/.
std::filesystem::path default_data_root();

// MPI-FAUST registrations: <raw>/training/registrations/tr_reg_000.ply … tr_reg_099.ply; raw_dir
// may be the MPI-FAUST root or the registrations folder itself. Label = subject = index / 10
// ("subject_0".."subject_9"), split "all", ground truth = identity onto tr_reg_000 (shared
// template topology). Returns the manifest path.
std::filesystem::path prepare_faust_reg(const std::filesystem::path& raw_dir, const PrepareOptions& options);

// TOSCA high resolution, either release (searched recursively under raw_dir):
//   .mat:   <name>.mat holding struct `surface` with X, Y, Z (n×1) and TRIV (m×3, 1-based);
//   ASCII:  <name>.vert (n lines "x y z") + <name>.tri (m lines "i j k", 1-based).
// Label = class = stem without trailing digits (cat0 → cat). Shapes of a class share the vertex
// numbering of the class's null shape "<class>0", so gt/<id>.txt indexes that shape (identity up
// to vertices removed by validation). Returns the manifest path.
std::filesystem::path prepare_tosca(const std::filesystem::path& raw_dir, const PrepareOptions& options);

// Kids (Rodolà et al. 2014, https://cvg.cit.tum.de/data/datasets/kids): 32 meshes of two children
// in 16 poses each; OFF (PLY/OBJ also read), searched recursively under raw_dir. The paper uses two
// labels (the two subjects). The subject is derived from the file names by the first rule that
// applies (the download's exact naming is not documented by the paper):
//   1. the meshes lie in two or more different folders → label = the parent folder's name
//      (id = path relative to raw_dir without extension, '/' → '_');
//   2. the file stems without their trailing number take two or more values (e.g. "kidA03",
//      "kidB03") → label = that prefix, trailing '_'/'-' removed (id = stem);
//   3. otherwise (one common prefix, e.g. kid00 … kid31) → the trailing number n, counted from 0
//      (from 1 when the smallest number is 1), gives label "subject_<n / 16>": shapes 0–15 are
//      the first child, 16–31 the second (id = stem).
// A stem without a trailing number under rule 3 → DatasetError naming the file. No ground truth:
// the meshes are not assumed to share a vertex numbering. Returns the manifest path.
std::filesystem::path prepare_kids(const std::filesystem::path& raw_dir, const PrepareOptions& options);

// SHREC'20 track B (non-isometric correspondence, Dyke et al. 2020, http://robertodyke.com/shrec2020/),
// high-resolution models: 14 meshes (OBJ as distributed; PLY/OFF also read) of 11 animal classes,
// named <class>.obj or <class>_<letter>.obj (camel_a, camel_b, …). Label = class = lower-case stem
// with a trailing "_<single letter>" variant suffix removed (camel_b → camel); id = stem. Searched
// recursively; when both the high- and low-resolution releases are unpacked under raw_dir, files
// under a folder whose name contains "lores" are skipped. Two files with the same stem →
// DatasetError naming both. No dense ground truth (the track's ground truth is sparse landmarks).
std::filesystem::path prepare_shrec20b(const std::filesystem::path& raw_dir, const PrepareOptions& options);

// SCAPE (Anguelov et al. 2005) registered meshes mesh000 … mesh070 (.ply or .off, searched
// recursively; 71 in the paper). One label "scape" (the paper: no class retrieval, one-label
// manifest). The meshes share the template topology, so gt/<id>.txt indexes the vertices of the
// first mesh (normally mesh000), identity up to vertices removed by validation, as for FAUST-Reg.
std::filesystem::path prepare_scape(const std::filesystem::path& raw_dir, const PrepareOptions& options);

// Remeshed variants from the functional-map literature (FAUST_r, SCAPE_r, TOSCA_r: each shape
// remeshed independently, so no shared vertex numbering). `name` is "faust_r", "scape_r" or
// "tosca_r" ('-' accepted for '_'; anything else → UnknownNameError); the dataset is written to
// <data_root>/<name>/. raw_dir is searched recursively for meshes (.off, also .ply/.obj; usually
// under shapes/ or off/) and for .vts files (usually under corres/ or vts/), matched by stem;
// a mesh without a .vts → DatasetError naming the mesh, a .vts without a mesh is ignored (warning).
// Labels: faust_r: "subject_<n / 10>" with n the stem's trailing number (tr_reg_042 → subject_4);
// scape_r: "scape"; tosca_r: stem without trailing digits (cat3 → cat). Order: by stem prefix,
// then trailing number.
//
// Raw .vts file: one line per vertex t of the common template (T lines, the same T for every
// shape of the dataset), holding the 1-based index of the raw shape vertex corresponding to t.
// A value outside 1..(raw vertex count) or a line count that differs from the other files'
// (the most common count is taken as T) → DatasetError naming the file.
// Written per shape (indices refer to the processed mesh, after validation dropped vertices):
//   vts/<id>.txt  T lines: line t = 0-based vertex of meshes/<id>.off corresponding to template
//                 vertex t, -1 when validation removed that vertex (template → shape; lossless,
//                 the direction used by the literature's evaluation: pairs (vts_x[t], vts_y[t]));
//   gt/<id>.txt   the manifest's correspondence_file, one line per processed vertex v: the
//                 template vertex t corresponding to v, i.e. the smallest t with vts[t] = v, -1
//                 when no template vertex maps to v (shape → template, the direction of every
//                 other dataset's gt/). The "reference shape" of these files is the template,
//                 which is not a shape: manifest.reference_id stays empty. Pair ground truth
//                 composed through gt/ loses template vertices whose shape vertex is shared with a
//                 smaller t; use read_template_correspondence for the lossless map.
std::filesystem::path prepare_remeshed(const std::string& name, const std::filesystem::path& raw_dir,
                                       const PrepareOptions& options);

// vts/<id>.txt of a shape prepared by prepare_remeshed (see above): template vertex → processed
// shape vertex (0-based, -1 = removed). DatasetError naming the file when it is missing, malformed
// or holds an index outside -1..shape.vertices-1.
std::vector<int> read_template_correspondence(const Manifest& manifest, const ShapeEntry& shape);
std::filesystem::path template_correspondence_path(const Manifest& manifest, const ShapeEntry& shape);

// Any folder of OFF/PLY/OBJ files (recursive, sorted by path). Label = first capture group of
// `label_regex` searched in the file stem (the whole match if the regex has no group); a stem
// that does not match → DatasetError naming the file and the regex. Id = path relative to `dir`
// without extension, '/' replaced by '_'. No ground truth. Returns the manifest path.
std::filesystem::path import_dataset(const std::string& name, const std::filesystem::path& dir,
                                     const std::string& label_regex, const PrepareOptions& options);

enum class DatasetState {
  missing,      // neither a manifest nor <data_root>/raw/<name>/
  raw_present,  // <data_root>/raw/<name>/ exists but no manifest yet
  prepared,     // <data_root>/<name>/manifest.yaml exists
};

struct DatasetStatus {
  std::string name;
  DatasetState state = DatasetState::missing;
  std::filesystem::path
      where;                  // manifest (prepared), raw folder (raw_present), expected raw folder (missing)
  std::string download_hint;  // where to obtain the raw data and how to prepare it
  int shapes = 0;             // manifest entries when prepared, else 0
  std::string problem;        // non-empty when the manifest exists but cannot be read
};

// The paper's datasets in table order: faust_reg, tosca, kids, shrec20b, scape; then the remeshed
// variants faust_r, scape_r, tosca_r (not used by the paper; for correspondence experiments).
std::vector<DatasetStatus> dataset_status(const std::filesystem::path& data_root);
const char* to_string(DatasetState state);

}  // namespace pr
