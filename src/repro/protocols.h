#pragma once
// Building blocks shared by the experiment modules: descriptor and aggregation specs from YAML,
// dataset columns (with the synthetic/absent distinction), and the retrieval protocol
// local descriptors → encoder fit → global codes → cosine distances → mAP / top-1.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aggregate/encoding.h"
#include "repro/methods.h"
#include "repro/registry.h"
#include "retrieval/metrics.h"

namespace pr {

// A method entry of an experiment config: `descriptor: <name>` refers to experiments/descriptors.yaml;
// an optional `with:` mapping overrides fields of it (deep merge).
DescriptorSpec descriptor_from_method(ExperimentContext& context, const ConfigNode& method);
DescriptorSpec named_descriptor(ExperimentContext& context, const std::string& name);
// The entry `name` of a descriptors.yaml file with `overrides` (a JSON object, possibly nested)
// deep-merged over it, exactly as a method's `with:`; `where` names the overrides in errors (e.g.
// "--set"). An unknown name is a ConfigError with the closest entry; unknown or malformed keys
// are ConfigErrors naming the key. Used by `describe`, `match` and the Python module.
DescriptorSpec resolve_descriptor(const std::filesystem::path& library_file, const std::string& name,
                                  const nlohmann::json& overrides, const std::string& where);
// The merged mapping itself (the settings a user asked for, before defaults are filled in).
nlohmann::json merged_descriptor_settings(const std::filesystem::path& library_file, const std::string& name,
                                          const nlohmann::json& overrides);

AggregationProtocol parse_aggregation(const ConfigNode& node);
nlohmann::json to_json(const AggregationProtocol& protocol);

struct DatasetColumn {
  std::string name;                    // dataset name, e.g. synth_tosca
  std::string role;                    // what the config calls the column: faust_reg, tosca, ...
  std::string display;                 // header text, e.g. "FAUST-Reg" or "Synth. TOSCA"
  const Manifest* manifest = nullptr;  // null when unavailable
  std::string unavailable;             // reason, when manifest is null
  bool requested = false;              // named by --datasets: unavailable is then an error, not n/a
  bool synthetic() const { return manifest && manifest->synthetic; }
};

// Reads `datasets:` (a list of {role, name}) and applies --datasets (a list of names that replaces
// the configured columns; column i keeps the role of the config's column i). No I/O, so a config error is
// reported before any data is touched.
std::vector<DatasetColumn> read_dataset_columns(ExperimentContext& context, const ConfigNode& list);
// Opens each column's dataset (generating a synthetic view on first use). A dataset the config
// names that is unavailable is kept with a reason (its cells print n/a); one the user named with
// --datasets is a DatasetError naming it and how to prepare it.
void open_datasets(ExperimentContext& context, std::vector<DatasetColumn>& columns);
std::string display_name(const std::string& dataset_name);

struct RetrievalRun {
  RetrievalScores scores;
  Mat codes;
  FittedEncoder encoder;
};
RetrievalRun run_retrieval(Workspace& workspace, const Manifest& dataset, const DescriptorSpec& spec,
                           const AggregationProtocol& protocol, const std::vector<int>& fit = {});

// The local descriptors of a dataset's shapes as the retrieval stages see them: one content key per
// shape (everything that shape's descriptor depends on, normalisation included) and a loader. The
// codebook, the PCA basis and the codes + scores are cache entries keyed by these keys, so a warm
// run never loads the descriptors.
struct LocalSet {
  std::vector<std::string> keys;
  std::function<std::vector<Mat>()> load;
};
// A spec's normalised descriptors (Workspace::local_descriptors); the keys add the normalisation
// (and, for the dataset-fitted scopes, every shape's descriptor key and the fitting shapes).
LocalSet local_set(Workspace& workspace, const Manifest& dataset, const DescriptorSpec& spec,
                   const std::vector<int>& fit = {});
// Descriptors computed by a table itself: keyed by their content hashes.
LocalSet local_set_of(std::vector<Mat> locals);
// The retrieval protocol on any such set: codebook (stage "codebook"), projection ("pca-basis") and
// codes + scores ("retrieval") are cached separately, so a PCA sweep refits only the projection.
RetrievalRun run_retrieval(Workspace& workspace, const Manifest& dataset, const LocalSet& locals,
                           const AggregationProtocol& protocol, const std::vector<int>& fit = {});
// Cache keys of those three stages (tests check what they depend on).
struct RetrievalKeys {
  std::string codebook;    // empty for pooling
  std::string projection;  // empty without PCA
  std::string retrieval;
};
RetrievalKeys retrieval_keys(const std::vector<std::string>& local_keys, const std::vector<int>& labels,
                             const AggregationProtocol& protocol, const std::vector<int>& fit = {});

// docs/conventions.md#sign-of-l: per DGM scale t, the distance of 1/t to the nearest generalised eigenvalue
// of (L, M) over the dataset's shapes (min / median / max, absolute and relative to 1/t). The
// `paper` system is singular where the distance is 0. Uses the cached 48-eigenpair spectra.
nlohmann::json heat_resonance_report(Workspace& workspace, const Manifest& dataset,
                                     const DescriptorSpec& spec);

// The protocol cascade the paper audits (fig:protocol-audit), in pipeline order. Each stage names
// the config keys that choose it (paths in experiments/descriptors.yaml for descriptor stages, in a
// table config for the others), the code that computes it and its cache stages.
struct CascadeStage {
  std::string name;
  std::vector<std::string> descriptor_keys;   // keys of a descriptors.yaml entry (dgm)
  std::vector<std::string> aggregation_keys;  // keys of a table's `aggregation:` block
  std::string code;                           // source folder
  std::vector<std::string> cache_stages;      // Cache stage names it fills
};
const std::vector<CascadeStage>& protocol_cascade();

// Header comments, record entries and published-value comparison common to every table.
void describe_datasets(ExperimentContext& context, const std::vector<DatasetColumn>& columns,
                       ExperimentOutput& output);
// The config's `published:` block, as JSON (empty object if absent).
nlohmann::json published_values(ExperimentContext& context);

}  // namespace pr
