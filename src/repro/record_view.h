#pragma once
// Typed reads of a run record's `values` (docs/run-record.md#values): the summary tables read the
// cells of the tables they summarise through these, not through JSON key paths. A cell type names
// the fields its writers record under `reproduced`, each with to_json / from_json beside it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pr {

// A retrieval cell (tab:fair-vlad, tab:extended-baselines, tab:heat-steps, tab:foundation-probe, …).
struct RetrievalCell {
  double map = 0;   // mean average precision of leave-one-out cosine retrieval
  double top1 = 0;  // fraction of queries whose nearest other shape shares their label
};

// An extraction-timing cell (tab:efficiency, tab:extended-timing).
struct TimingCell {
  double seconds_per_shape = 0;  // mean wall seconds of one shape's extraction over the timed shapes
  int shapes_timed = 0;          // how many shapes (spread over the dataset) were timed
};

// A correspondence cell (tab:pyfm-correspondence): means over the ground-truth pairs.
struct CorrespondenceCell {
  double nn_error = 0;    // geodesic error / √area of the descriptor nearest-neighbour map
  double nn_hit = 0;      // its hit rate within the evaluation's fraction of the geodesic diameter
  double pyfm_error = 0;  // the same after the functional map fit + ZoomOut
  double pyfm_hit = 0;    // the hit rate after the functional map fit + ZoomOut
};

// Where a derived value came from: values.<role>.<row>.reproduced.<value> of another table's record.
struct CellSource {
  std::string table;  // "tab:heat-steps"
  std::string row;    // "vlad / 1"
  std::string value;  // the key inside reproduced, "map"
  bool operator==(const CellSource&) const = default;
};

// A protocol-cascade cell (tab:protocol-cascade): one mAP effect and the cells it was computed from.
struct EffectCell {
  double effect = 0;             // the factor's effect (a signed mAP difference, or a spread for "value")
  std::vector<CellSource> from;  // the cells it was computed from, in the factor's order
};

// One method's cell of a robustness row (tab:robustness-full-grid, tab:robustness-fixed:
// reproduced.<method>), the codebook frozen on the clean shapes.
struct RobustnessCell {
  double drop = 0;               // clean_map − perturbed_map
  double clean_map = 0;          // mAP of the clean shapes
  double perturbed_map = 0;      // mAP of the perturbed shapes encoded with the clean codebook
  double perturbed_top1 = 0;     // top-1 of the perturbed shapes
  double mean_vertex_ratio = 0;  // perturbed / clean vertex count, mean over the shapes
  double severity = 0;           // the perturbation's severity (perturb.h severity_meaning)
};

// "not available: needs DINOv2 features (<path>)" → "not available: needs DINOv2 features": the
// reason a table cell shows; the record keeps the full message with the file it looked for.
std::string brief_reason(const std::string& message);

// from_json throws nlohmann::json::exception when a field is missing or not a number.
void to_json(nlohmann::json& j, const RetrievalCell& cell);
void from_json(const nlohmann::json& j, RetrievalCell& cell);
void to_json(nlohmann::json& j, const TimingCell& cell);
void from_json(const nlohmann::json& j, TimingCell& cell);
void to_json(nlohmann::json& j, const CorrespondenceCell& cell);
void from_json(const nlohmann::json& j, CorrespondenceCell& cell);
void to_json(nlohmann::json& j, const CellSource& source);
void from_json(const nlohmann::json& j, CellSource& source);
void to_json(nlohmann::json& j, const EffectCell& cell);
void from_json(const nlohmann::json& j, EffectCell& cell);
void to_json(nlohmann::json& j, const RobustnessCell& cell);
void from_json(const nlohmann::json& j, RobustnessCell& cell);

// The `values` of one run record: values.<role>.<row> = {dataset, reproduced, published?}. Every
// accessor returns nullopt (or empty) when the dataset column, the row or the field is absent, or
// the cell holds text ("not available: …") where a number was expected.
class RecordView {
 public:
  explicit RecordView(nlohmann::json values) : values_(std::move(values)) {}

  bool has(const std::string& role) const;
  bool has(const std::string& role, const std::string& row) const;
  std::vector<std::string> rows(const std::string& role) const;  // in record (sorted) order
  // values.<role>.<row>.dataset, the dataset the cell was computed on, or "".
  std::string dataset(const std::string& role, const std::string& row) const;

  // values.<role>.<row>.reproduced, or nullptr.
  const nlohmann::json* reproduced(const std::string& role, const std::string& row) const;
  // The numeric leaf reproduced.<path…> of a cell.
  std::optional<double> number(const std::string& role, const std::string& row,
                               const std::vector<std::string>& path) const;

  std::optional<RetrievalCell> retrieval(const std::string& role, const std::string& row) const;
  // A cell holding one retrieval cell per aggregation (tab:dgm-linear: reproduced.<aggregation>).
  std::optional<RetrievalCell> retrieval(const std::string& role, const std::string& row,
                                         const std::string& aggregation) const;
  std::optional<TimingCell> timing(const std::string& role, const std::string& row) const;
  std::optional<CorrespondenceCell> correspondence(const std::string& role, const std::string& row) const;
  std::optional<EffectCell> effect(const std::string& role, const std::string& row) const;
  // The cell of `method` in a robustness row (reproduced.<method>).
  std::optional<RobustnessCell> robustness(const std::string& role, const std::string& row,
                                           const std::string& method) const;

  // The reason of a cell that says why it has no number: its text, or the first field of its object
  // that starts with "not available", shortened to the part before " (" (brief_reason); "" if none.
  std::string unavailable_reason(const std::string& role, const std::string& row) const;

  const nlohmann::json& json() const { return values_; }

 private:
  nlohmann::json values_;
};

}  // namespace pr
