#pragma once
// Helpers shared by experiment modules: the methods × datasets retrieval grid that several tables
// use, and small cell builders. Formatting stays in repro/table.
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "diagnostics/csas.h"
#include "diagnostics/side_classifier.h"
#include "repro/protocols.h"
#include "repro/record.h"
#include "repro/record_view.h"

namespace pr::experiments {

struct NamedMethod {
  std::string name;
  DescriptorSpec spec;
};
// Reads a list of {name, descriptor, with?} entries; `extra_keys` are further keys the caller reads.
std::vector<NamedMethod> read_methods(ExperimentContext& context, const ConfigNode& list,
                                      const std::vector<std::string>& extra_keys = {});

// The methods × datasets retrieval grid shared by several tables: scores[column][method] (empty for
// an unavailable dataset). Records each value (with its published counterpart) and, for DGM
// methods, the 1/t-to-spectrum distances.
using ScoreGrid = std::vector<std::vector<std::optional<RetrievalScores>>>;
ScoreGrid retrieval_grid(ExperimentContext& context, const std::vector<DatasetColumn>& columns,
                         const std::vector<NamedMethod>& methods,
                         const std::function<const AggregationProtocol&(std::size_t method)>& protocol_of,
                         ExperimentOutput& output);

// Cell "mAP / top-1" for a retrieval result, or "n/a" parts when the dataset is unavailable.
Cell map_top1_cell(const RetrievalScores* scores);
Column dataset_metric_column(const DatasetColumn& column,
                             std::vector<std::pair<std::string, Direction>> metrics);

// For every DGM method: the heat system used and the distance of 1/t to the nearest eigenvalue,
// into the run record under heat_resonance.<dataset>.<method>.
void record_heat_resonance(ExperimentContext& context, const DatasetColumn& column,
                           const std::vector<NamedMethod>& methods);

// A row variant of an ablation table: printed labels (one per `label_keys` entry, in order) and a
// descriptor (`descriptor:` + optional `with:` overrides). `key` (labels joined by " / ") names the
// variant in the run record and in `published:`.
struct Variant {
  std::vector<std::string> labels;
  DescriptorSpec spec;
  std::string key;
};
std::vector<Variant> read_variants(ExperimentContext& context, const ConfigNode& list,
                                   const std::vector<std::string>& label_keys,
                                   const std::vector<std::string>& extra_keys = {});

// `aggregations:` — a mapping name → aggregation protocol (parse_aggregation), in file order (the
// order rows are printed in).
struct NamedAggregation {
  std::string name;
  AggregationProtocol protocol;
};
std::vector<NamedAggregation> read_aggregations(const ConfigNode& node);
nlohmann::json to_json(const std::vector<NamedAggregation>& aggregations);

// `timing:` block of tables with a runtime column.
struct TimingOptions {
  int shapes = 10;   // shapes timed per dataset, spread evenly over the manifest (0 = all)
  int decimals = 2;  // printed decimals of the seconds
};
TimingOptions read_timing(const ConfigNode& node);
// `count` manifest indices spread evenly over n shapes (count <= 0 or >= n: all of them).
std::vector<std::size_t> spread_indices(std::size_t n, int count);
// Where and when the runtimes of a table were measured (cached measurements keep their own).
struct TimingProvenance {
  std::set<std::string> hosts;
  std::set<int> threads;
  std::string earliest, latest;  // ISO 8601 UTC
  int measured = 0;              // timed by this run
  int reused = 0;                // read from the cache
  void add(const ExtractionTiming& timing);
};
// Mean wall seconds of a fresh (uncached) extraction per shape over the spread indices; `label`
// names the method in the progress line. Each shape's measurement is cached with its host and date
// and reused on later runs (--retime measures again); `provenance` collects them.
double mean_extraction_seconds(ExperimentContext& context, const Manifest& dataset,
                               const DescriptorSpec& spec, const TimingOptions& timing,
                               const std::string& label, TimingProvenance* provenance = nullptr);
// The timing table's header comment (hosts, threads, dates of the measurements; the same text for a
// cold run and a warm rerun that reuses them) and the run-record entry `timing_provenance`.
void add_timing_provenance(ExperimentContext& context, ExperimentOutput& output,
                           const TimingProvenance& provenance);

// Frozen-codebook robustness (paper, "Robustness protocol"): the encoder (codebook + PCA) fitted on
// the clean shapes is applied unchanged to the perturbed shapes; drop = clean mAP − perturbed mAP.
enum class RobustnessRetrieval {
  perturbed_set,                    // every shape perturbed, ranked among the perturbed shapes
  perturbed_queries_clean_gallery,  // perturbed queries ranked against the clean shapes
};
RobustnessRetrieval robustness_retrieval_from_config(const ConfigNode& config);  // key `retrieval`
// How the perturbed shapes' local descriptors are normalised before the frozen encoder
// (`perturbed_normalization`): as the spec says on each perturbed shape (own, the default), with
// the z-score statistics of the shape's CLEAN version (clean_shape: statistics frozen from the clean
// set), or not at all (skipped). Only per-shape-normalised methods (DGM) differ. Together with
// `perturbed_scale: none` (Perturbation::rescale_to_unit_area) these are the candidate readings of
// a perturbation path that loses the per-shape normalisation.
enum class PerturbedNormalization { own, clean_shape, skipped };
PerturbedNormalization perturbed_normalization_from_config(const ConfigNode& config);
struct RobustnessResult {
  double clean_map = 0, perturbed_map = 0, perturbed_top1 = 0, drop = 0;
  double mean_vertex_ratio = 0;  // perturbed / clean vertex count, mean over shapes
};
RobustnessResult frozen_codebook_drop(ExperimentContext& context, const Manifest& dataset,
                                      const DescriptorSpec& spec, const AggregationProtocol& protocol,
                                      const Perturbation& perturbation, RobustnessRetrieval retrieval,
                                      PerturbedNormalization normalization = PerturbedNormalization::own);
// `perturbations:` list of {kind, severity} or {kind, severities: [...]} → in file order.
std::vector<Perturbation> read_perturbations(const ConfigNode& list, std::uint64_t seed);

// The common end of a table's config reading: accepts the keys every paper config may carry
// (caption, published, tolerance), rejects any other unread key, opens the datasets and starts the
// output with their provenance lines.
ExperimentOutput open_table_run(ExperimentContext& context, std::vector<DatasetColumn>& columns);
// An empty table with the experiment's label and its config's caption.
Table paper_table(ExperimentContext& context);

// A cell with one number, or "n/a" when absent.
Cell number_or_na(const std::optional<double>& value, int decimals = 3);
// Fills the rest of `row`, up to the table's column count, with "n/a" (a dataset that is absent):
// the count follows the table's columns instead of being written out beside them.
void pad_with_not_available(Row& row, const Table& table);

// Records reproduced values and, for real datasets with published values, the comparison.
void record_value(ExperimentOutput& output, const nlohmann::json& published, const DatasetColumn& column,
                  const std::string& row, const nlohmann::json& reproduced);

// --- Shared by the correspondence and contract tables ---

struct ShapePair {
  std::size_t source = 0;  // manifest indices
  std::size_t target = 0;
};

// `count` pairs of shapes with the same label: labels in sorted order, round-robin; the r-th pair of
// a label is its members (2r mod m, (2r+1) mod m) in manifest order (m members), i.e. disjoint
// consecutive poses first. DatasetError if no label has two shapes; a dataset with fewer distinct
// pairs gives those it has (with a warning; the tables record the count).
std::vector<ShapePair> same_label_pairs(const Manifest& dataset, int count);

// --- Partial ground truth (one rule for every table that uses it) ---
// A shape has ground truth when the manifest lists a correspondence file for it (or it is the
// reference shape, which maps to itself). Pairs are drawn only among such shapes; within a pair,
// evaluation points (and CSAS rows) are the vertices that have a ground-truth image, and
// tab:synchronized-seed-dgm moves a source seed without an image to the nearest vertex that has
// one. The shares used are recorded under `ground_truth` and, when any is below 100 %, in a table
// note. A dataset where no label has two shapes with ground truth is "n/a" (NotApplicableError).
bool has_ground_truth(const Manifest& dataset, std::size_t index);
std::vector<std::size_t> shapes_with_ground_truth(const Manifest& dataset);
// same_label_pairs over the shapes with ground truth only (identical to it when all have it).
std::vector<ShapePair> ground_truth_pairs(const Manifest& dataset, int count);
// The shares of the rule above for one dataset column: shapes with ground truth, and the mean over
// pairs of the fraction of evaluated vertices that have an image (`vertices_with_image`, one value
// per pair); `seeds_moved` (optional, one per pair) is the fraction of seeds moved.
void report_ground_truth(ExperimentContext& context, Table& table, const Manifest& dataset,
                         const std::vector<double>& vertices_with_image,
                         const std::vector<double>& seeds_moved = {});
// The fraction of entries of a per-vertex map that are >= 0 (have an image).
double mapped_fraction(const std::vector<int>& map);

// Mean and population standard deviation (ddof 0) over shapes or pairs; NaN for none.
struct MeanSpread {
  double mean = 0.0;
  double std = 0.0;
};
MeanSpread mean_spread(const std::vector<double>& values);

// CSAS settings (`lambda`, `train_fraction`, `seed`; defaults of CsasOptions), validated.
CsasOptions read_csas_options(const ConfigNode& node);

// --- Cached diagnostics: the same results as the direct calls, as cache entries keyed by the
// content hashes of their inputs and every option, so a rerun fits nothing. ---

// csas(source, target, correspondence, options) (stage "csas").
CsasResult cached_csas(Workspace& workspace, const Mat& source, const Mat& target,
                       const std::vector<int>& correspondence, const CsasOptions& options);
std::string csas_key(const Mat& source, const Mat& target, const std::vector<int>& correspondence,
                     const CsasOptions& options);
// side_classifier(descriptors, labels, options) (stage "side-classifier").
SideResult cached_side_classifier(Workspace& workspace, const std::vector<Mat>& descriptors,
                                  const std::vector<std::vector<int>>& labels, const SideOptions& options);
std::string side_classifier_key(const std::vector<Mat>& descriptors,
                                const std::vector<std::vector<int>>& labels, const SideOptions& options);

// brief_reason (the short reason a cell shows) is repro/record_view.h's.

// The interpretation sentences of one probe row (probe tables' configs): `supported`, the paper's
// reading, and `contrary`, the reading when the computed effects do not support it. Both may quote
// computed text through {name} placeholders.
struct Interpretation {
  std::string supported;
  std::string contrary;
  // The sentence `holds` selects, each {name} replaced by fields.at(name).
  std::string say(bool holds, const std::map<std::string, std::string>& fields) const;
};
// Reads {supported, contrary}; a placeholder other than `fields` is a config error naming the key.
Interpretation read_interpretation(const ConfigNode& node, const std::vector<std::string>& fields);

}  // namespace pr::experiments
