#pragma once
// Internals of dataset preparation (public interface: data/prepare.h, data/raw_readers.h), shared
// by its translation units: the pipeline every dataset goes through (pipeline.cpp), the raw readers
// (raw_readers.cpp), one recipe per dataset (faust_reg, tosca, kids, shrec20b, scape, remeshed,
// import) and the dataset catalogue (status.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include "data/manifest.h"
#include "data/prepare.h"

namespace pr::prepare_detail {

namespace fs = std::filesystem;

enum class RawFormat { mesh_file, tosca_mat, tosca_ascii };

// One raw shape to prepare: where it comes from and what it will be called.
struct RawShape {
  std::string id;
  std::string label;
  RawFormat format = RawFormat::mesh_file;
  fs::path source;           // mesh file, .mat, or .vert
  fs::path triangles;        // .tri for the ASCII TOSCA release
  std::string reference_id;  // ground-truth target ("" = no ground truth)
  fs::path vts;              // template correspondence of a remeshed shape ("" = none)
};

// How a dataset's gt/<id>.txt files are obtained.
enum class GroundTruth {
  none,
  shared_topology,  // raw vertex numbering shared with RawShape::reference_id
  template_vts,     // per-shape .vts files onto a common template (remeshed datasets)
};

// "paper_repro <version> <what>", the manifest's `generator` field.
std::string generator_string(const std::string& what);
std::string lowercase_extension(const fs::path& path);
std::string lowercase(std::string text);

// Prepares every raw shape (in parallel; the output does not depend on threads), writes the ground
// truth and then, last and atomically, the manifest. Returns the manifest path; an existing
// manifest is kept and returned unless options.overwrite.
fs::path run_preparation(Manifest manifest, const std::vector<RawShape>& raws, const PrepareOptions& options,
                         GroundTruth ground_truth);

// DatasetError naming `dir` ("does not exist" or "not a directory") and what was `expected` there.
void require_directory(const fs::path& dir, const std::string& expected);
// Files under `dir` (recursively), sorted by path so the order never depends on the file system.
std::vector<fs::path> files_under(const fs::path& dir);
// Meshes (.off/.ply/.obj) under `dir`, sorted, never including our own output folder when it lies
// inside `dir`.
std::vector<fs::path> mesh_files_under(const fs::path& dir, const fs::path& dataset_dir);

// "tr_reg_042" → {"tr_reg_", 42}; no trailing digits → {stem, -1}.
struct StemParts {
  std::string prefix;
  long long number = -1;
};
StemParts split_trailing_number(const std::string& stem);
// Trailing '_', '-' and ' ' removed.
std::string trim_separators(std::string text);
// Natural order (prefix, then trailing number, then the stem itself) so that cat2 < cat10.
void sort_by_stem(std::vector<RawShape>& raws);
// DatasetError naming both sources when two raw shapes share an id.
void require_unique_ids(const std::vector<RawShape>& raws);

}  // namespace pr::prepare_detail
