#pragma once
// Per-vertex features produced outside this artifact (DINOv2-small lifts: the weights cannot be
// downloaded here), read from NumPy .npy files.
//
// File format (one file per shape):
//   <dataset dir>/features/<feature name>/<shape id>.npy
//   e.g. data/faust_reg/features/dinov2_small/tr_reg_000.npy, where <dataset dir> is the folder of
//   the dataset's manifest.yaml and <shape id> the manifest's `id`.
//   - NumPy .npy format version 1.0, 2.0 or 3.0;
//   - dtype little-endian float32 ('<f4') or float64 ('<f8'); fortran_order False (C order);
//   - shape (#V, d): row i is the feature of vertex i of the processed mesh meshes/<shape id>.off
//     (the mesh this artifact loads, same vertex order), d channels (384 for DINOv2-small);
//   - every value finite.
// Producing such a file in Python:
//   import numpy as np
//   feats = lift_dinov2_to_vertices(mesh)            # (#V, 384), any float dtype
//   np.save(f"{dataset_dir}/features/dinov2_small/{shape_id}.npy",
//           np.ascontiguousarray(feats, dtype="<f4"))
#include <filesystem>
#include <string>

#include "core/types.h"

namespace pr {

// Reads a 2-D float32/float64 .npy as a #rows×#cols matrix. expected_rows >= 0 checks the row
// count. Throws DatasetError naming the file: missing file, bad magic or header, other dtype,
// Fortran order, other rank, row count, truncated data or a non-finite value.
Mat read_npy_matrix(const std::filesystem::path& path, Eigen::Index expected_rows = -1);
// Writes a matrix as a C-order .npy (version 1.0), '<f4' or '<f8'; atomic.
void write_npy_matrix(const std::filesystem::path& path, const Mat& values, bool float32 = false);

// <dataset folder>/features/<feature name>/<shape id>.npy (the layout above).
std::filesystem::path external_feature_path(const std::filesystem::path& dataset_folder,
                                            const std::string& feature_name, const std::string& shape_id);

}  // namespace pr
