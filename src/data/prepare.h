#pragma once
// Dataset preparation from the user's own download (raw datasets are never bundled).
// Paper, Data availability: "reading the original meshes, converting them to a common OFF
// representation, centering and area-normalizing the surface, assigning shape identifier, label,
// and split metadata, and writing the manifests consumed by descriptor extraction."
//
// Every preparer writes <data_root>/<name>/{meshes/<id>.off, gt/<id>.txt, manifest.yaml}: each raw
// mesh is read, validated (largest component kept, warnings logged), centred and scaled to area 1,
// written as OFF and checksummed. The manifest is written last and atomically, so an interrupted
// run never leaves a manifest pointing at missing or half-written files.
#include <filesystem>
#include <string>
#include <vector>

namespace pr {

struct PrepareOptions {
  std::filesystem::path data_root;  // output root; the dataset goes to <data_root>/<name>/
  // false: an existing <data_root>/<name>/manifest.yaml is kept and its path returned as is.
  bool overwrite = false;
};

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
  std::filesystem::path where;  // manifest (prepared), raw folder (raw_present), expected raw folder (missing)
  std::string download_hint;    // where to obtain the raw data and how to prepare it
  int shapes = 0;               // manifest entries when prepared, else 0
  std::string problem;          // non-empty when the manifest exists but cannot be read
};

// The paper's datasets in table order: faust_reg, tosca, kids, shrec20b, scape.
std::vector<DatasetStatus> dataset_status(const std::filesystem::path& data_root);
const char* to_string(DatasetState state);

}  // namespace pr
