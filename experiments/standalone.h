#pragma once
// Descriptors and correspondences for anyone's meshes, outside any dataset. `paper_repro describe`,
// `paper_repro match` and the Python module (python/) all call these functions, so the three give
// the same numbers bit for bit.
//
// Every mesh goes through prepare_mesh (data/prepare.h) first, as `data import` does: validated
// with the largest component kept, centred, scaled to unit area (the conventions of
// experiments/descriptors.yaml assume unit area). Results are returned in the vertex order of
// the INPUT: a vertex that validation removed (unreferenced, or in a smaller component) gets a row
// of NaN in a descriptor and -1 in a point map.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "correspondence_common.h"
#include "data/prepare.h"
#include "repro/methods.h"
#include "repro/workspace.h"

namespace pr::experiments {

// `key=value` assignments (dotted keys, YAML values: `heat.system=as_written`,
// `heat.scales=[0.01,0.05]`) → one nested JSON object, the shape of a config's `with:` block.
// InvalidInputError naming `where` and the assignment if it has no '=' or an empty key.
nlohmann::json overrides_from_assignments(const std::vector<std::string>& assignments,
                                          const std::string& where);
// Merges `value` at the dotted `key` into `overrides` (the Python keyword form of one assignment).
void add_override(nlohmann::json& overrides, const std::string& key, const nlohmann::json& value);

// experiments_dir/descriptors.yaml
std::filesystem::path descriptor_library_file(const std::filesystem::path& experiments_dir);

// The descriptor of a prepared mesh in ITS OWN (processed) vertex order: the raw local descriptor
// then the spec's per-shape normalisation (none or per_shape; a dataset-fitted one is an
// InvalidInputError). With a workspace, spectra and raw descriptors come from / go to its cache
// (the same entries a dataset shape with this mesh uses); without one nothing is cached.
Mat processed_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec, Workspace* workspace,
                         const std::string& what);

// processed_descriptor scattered to the input's vertex order (#V_input × d, NaN rows for vertices
// validation removed).
Mat describe_prepared_mesh(const PreparedMesh& mesh, const DescriptorSpec& spec, Workspace* workspace,
                           const std::string& what);

// --- match ---

struct MatchRequest {
  std::string descriptor = "wks";
  nlohmann::json overrides = nlohmann::json::object();  // on the descriptor (--set)
  std::optional<int> k;                                 // fit basis size (default: the config's fit.k, 35)
  // ZoomOut from the fitted k to this size (default kDefaultZoomoutFinal); equal to k: no ZoomOut.
  std::optional<int> zoomout_final;
  bool no_zoomout = false;     // the fitted map's own point map
  std::optional<int> samples;  // evaluated target vertices (0 = all)
};
inline constexpr int kDefaultZoomoutFinal = 80;

struct MatchSettings {
  std::string descriptor_name;
  DescriptorSpec descriptor;
  FmapProtocol protocol;  // fit.k = k, zoomout iterations/step, spectrum count ≥ the final size
  int k = 35;
};
// The pyFM protocol of experiments/tab_pyfm_correspondence.yaml (`matching:` and `evaluation:`,
// read by read_fmap_protocol) with the request's k, ZoomOut size and sample count; the descriptor
// from descriptors.yaml with the overrides. InvalidInputError on k < 2 or a final size below k.
MatchSettings match_settings(const std::filesystem::path& experiments_dir, const MatchRequest& request);

struct MatchQuality {
  double mean_geodesic_error = 0;     // mean d_source(pred, gt) / √(source area)
  double hit_rate = 0;                // fraction within 10 % of the source's geodesic diameter
  double nn_mean_geodesic_error = 0;  // the same for the descriptor nearest-neighbour map
  double nn_hit_rate = 0;
  int evaluated = 0;          // target vertices scored
  int with_ground_truth = 0;  // target vertices that have a ground-truth source vertex
};

struct MatchResult {
  // #V_target_input: the source vertex (input numbering) matched to each target vertex, -1 where
  // validation removed the target vertex. Direction: target → source (pyFM's p2p_21).
  std::vector<int> target_to_source;
  FunctionalMapFitSummary fit;
  double fit_zoomout_seconds = 0;
  std::optional<MatchQuality> quality;  // with ground truth
};

// Ground truth in input numbering: for each target input vertex, its source input vertex or -1.
// `on_zoomout_iteration(done, total)` is forwarded to ZoomOut (progress).
MatchResult match_prepared_meshes(const PreparedMesh& source, const PreparedMesh& target,
                                  const MatchSettings& settings, const std::vector<int>* ground_truth,
                                  Workspace* workspace,
                                  const std::function<void(int, int)>& on_zoomout_iteration = {});

// Reads `--gt`: one file → per target input vertex the source input vertex (`.vts`: 1-based, as
// MATLAB writes them; any other extension: 0-based, -1 = none; one line per target vertex); two
// `.vts` files (source's, then target's, each template vertex → 1-based shape vertex, the
// FAUST_r/SCAPE_r/TOSCA_r layout) → composed through the template (lowest template vertex wins).
// DatasetError naming the file on a bad line, count or index.
std::vector<int> read_match_ground_truth(const std::vector<std::filesystem::path>& files,
                                         const std::filesystem::path& source_mesh, int source_vertices,
                                         const std::filesystem::path& target_mesh, int target_vertices);

}  // namespace pr::experiments
