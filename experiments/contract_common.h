#pragma once
// Shared by the descriptor–solver contract tables (tab:spectral-compressibility, tab:csas-extended,
// tab:symmetry-side): method rows that may be unavailable (lifted image features), per-shape local
// descriptors of a few shapes, same-subject pairs with their ground-truth correspondence, and side
// labels. Header-only so the group needs no build change.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "data/manifest.h"
#include "diagnostics/side_classifier.h"
#include "mesh/geometry.h"
#include "repro/config.h"
#include "repro/workspace.h"

namespace pr::experiments::contract {

// A row of a contract table. `needs` (optional YAML key) marks a method whose definition or inputs
// may be missing in this build or on this machine (e.g. DINOv2 features): then the row prints
// "not available: needs <needs>" instead of failing the table, and the record says why.
struct ContractMethod {
  std::string name;
  std::string descriptor;              // descriptors.yaml entry
  std::optional<DescriptorSpec> spec;  // empty when unavailable
  std::string needs;                   // "" for a required method
  std::string unavailable;             // why the spec is empty (or why computing it failed)
};

inline std::string not_available_text(const ContractMethod& method) {
  return "not available: needs " + method.needs;
}

inline std::vector<ContractMethod> read_contract_methods(ExperimentContext& context, const ConfigNode& list) {
  const ConfigNode library = ConfigNode::load_file(context.experiments_dir / "descriptors.yaml");
  std::vector<ContractMethod> methods;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    ContractMethod method;
    method.name = item["name"].as_string();
    method.descriptor = item["descriptor"].as_string();
    method.needs = item.get_string("needs", "");
    for (const auto& other : methods)
      if (other.name == method.name) item.fail("duplicate method '" + method.name + "'");
    if (method.needs.empty()) {
      method.spec = descriptor_from_method(context, item);
    } else if (!library.has(method.descriptor)) {
      method.unavailable = "descriptor '" + method.descriptor + "' is not defined in descriptors.yaml";
      item.allow({"with"});
    } else {
      // Defined but not parseable by this build (e.g. a family compiled only with optional
      // dependencies): the row is unavailable, not the table.
      try {
        method.spec = descriptor_from_method(context, item);
      } catch (const ConfigError& error) {
        method.unavailable = error.what();
      }
    }
    item.reject_unknown();
    methods.push_back(std::move(method));
  }
  if (methods.empty()) list.fail("needs at least one method");
  return methods;
}

// The local descriptor of one shape as the method defines it (raw, then the per-shape
// normalisation of the spec; dataset-fitted normalisations are refused by name).
inline Mat shape_descriptor(Workspace& workspace, const Manifest& dataset, std::size_t index,
                            const DescriptorSpec& spec, const std::string& method_name) {
  return normalize_shape_descriptor(workspace.raw_local_descriptor(dataset, index, spec), spec.normalization,
                                    method_name);
}

// Descriptors of the listed shapes (parallel over shapes, deterministic), keyed by shape index.
inline std::map<std::size_t, Mat> shape_descriptors(Workspace& workspace, const Manifest& dataset,
                                                    const std::vector<std::size_t>& indices,
                                                    const DescriptorSpec& spec,
                                                    const std::string& method_name) {
  std::vector<std::size_t> unique = indices;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  std::vector<Mat> computed(unique.size());
  {
    Progress progress("descriptors " + method_name + " " + dataset.name, unique.size(), "shapes");
    parallel_for(unique.size(), [&](std::size_t k) {
      computed[k] = shape_descriptor(workspace, dataset, unique[k], spec, method_name);
      progress.tick();
    });
  }
  std::map<std::size_t, Mat> out;
  for (std::size_t k = 0; k < unique.size(); ++k) out.emplace(unique[k], std::move(computed[k]));
  return out;
}

// Shape → reference-shape vertex map from the manifest's gt/ file; the reference shape itself
// (id == reference_id) maps by identity. DatasetError when a shape has no ground truth.
inline std::vector<int> reference_map(const Manifest& dataset, std::size_t index) {
  const ShapeEntry& shape = dataset.shapes[index];
  if (!shape.correspondence_file.empty())
    return read_vertex_ints(dataset.folder / shape.correspondence_file, shape.vertices);
  if (!dataset.reference_id.empty() && shape.id == dataset.reference_id) {
    std::vector<int> identity(static_cast<std::size_t>(shape.vertices));
    for (int v = 0; v < shape.vertices; ++v) identity[static_cast<std::size_t>(v)] = v;
    return identity;
  }
  throw DatasetError(dataset.name + ": shape '" + shape.id +
                     "' has no ground-truth correspondence file (gt/)");
}

// Ground-truth map source vertex → target vertex (−1: none) through the common reference: the
// target vertex is the lowest-index target vertex with the same reference vertex (shared topology:
// the identity).
inline std::vector<int> pair_correspondence(const Manifest& dataset, std::size_t source, std::size_t target) {
  const std::vector<int> source_ref = reference_map(dataset, source);
  const std::vector<int> target_ref = reference_map(dataset, target);
  int reference_size = 0;
  for (int r : source_ref) reference_size = std::max(reference_size, r + 1);
  for (int r : target_ref) reference_size = std::max(reference_size, r + 1);
  std::vector<int> target_of_reference(static_cast<std::size_t>(reference_size), -1);
  for (std::size_t v = target_ref.size(); v-- > 0;)  // descending, so the lowest index is kept
    if (target_ref[v] >= 0)
      target_of_reference[static_cast<std::size_t>(target_ref[v])] = static_cast<int>(v);
  std::vector<int> correspondence(source_ref.size(), -1);
  for (std::size_t v = 0; v < source_ref.size(); ++v)
    if (source_ref[v] >= 0) correspondence[v] = target_of_reference[static_cast<std::size_t>(source_ref[v])];
  return correspondence;
}

// Fallback side rule for datasets without side/ files: the mass-centred coordinate along `axis`,
// vertices within margin_edges × mean edge length of the median plane labelled 0 (the built-in
// benchmark's rule: 0.75 mean edges on the rest-pose x coordinate).
struct SideRule {
  int axis = 0;
  double margin_edges = 0.75;
};

// `side_fallback:` {axis, margin_edges}, or the scalar `none` (no fallback: a dataset without side/
// files has no side labels).
inline std::optional<SideRule> read_side_rule(const ConfigNode& node) {
  if (node.is_scalar()) {
    if (node.as_string() != "none") node.fail("expected a mapping {axis, margin_edges} or none");
    return std::nullopt;
  }
  SideRule rule;
  rule.axis = static_cast<int>(node.get_int("axis", rule.axis));
  rule.margin_edges = node.get_double("margin_edges", rule.margin_edges);
  node.reject_unknown();
  if (rule.axis < 0 || rule.axis > 2) node.fail("axis must be 0, 1 or 2");
  if (!(rule.margin_edges >= 0)) node.fail("margin_edges must be >= 0");
  return rule;
}

// Coordinate-rule side labels of one shape (−1/0/+1).
inline std::vector<int> coordinate_side_labels(Workspace& workspace, const Manifest& dataset,
                                               std::size_t index, const SideRule& rule, MassType mass_type) {
  const ShapeGeometry& geometry = workspace.geometry(dataset, index);
  const Vec& mass = geometry.mass(mass_type);
  const Vec coordinate = geometry.mesh.V.col(rule.axis);
  const Vec centred = coordinate.array() - mass.dot(coordinate) / mass.sum();
  return side_labels_from_coordinate(centred, rule.margin_edges * mean_edge_length(geometry.mesh));
}

// Where side labels come from, on any dataset (the one rule of tab:symmetry-side and
// tab:mechanism-probes): the dataset's side/ files, and then only the shapes that have one (up to
// `count`, spread evenly over them; labels from two sources are never mixed). When no shape has a
// side file, the table's `side_fallback` coordinate rule labels every shape; with `side_fallback:
// none`, or fewer than two labelled shapes, there are none and `unavailable` says why ("n/a").
struct SideLabels {
  std::vector<std::size_t> shapes;       // manifest indices, ascending
  std::vector<std::vector<int>> labels;  // per shape, −1/0/+1 per vertex
  std::string source;                    // "side_files" or "coordinate_rule"
  std::size_t shapes_with_side_files = 0;
  std::size_t dataset_shapes = 0;
  std::string unavailable;  // empty when there are labels
  bool available() const { return unavailable.empty(); }
  // Shares for the run record, and a table note when only some shapes have side files ("" if none).
  nlohmann::json to_json(const std::optional<SideRule>& fallback) const {
    nlohmann::json j = {{"source", source.empty() ? "none" : source},
                        {"shapes_used", shapes.size()},
                        {"shapes_with_side_files", shapes_with_side_files},
                        {"dataset_shapes", dataset_shapes},
                        {"from_side_files", source == "side_files" ? shapes.size() : 0},
                        {"from_coordinate_rule", source == "coordinate_rule" ? shapes.size() : 0}};
    if (fallback) j["fallback_rule"] = {{"axis", fallback->axis}, {"margin_edges", fallback->margin_edges}};
    if (!available()) j["unavailable"] = unavailable;
    return j;
  }
  std::string note(const std::string& dataset_name) const {
    if (!available() || source != "side_files" || shapes_with_side_files == dataset_shapes) return "";
    return dataset_name + ": side labels from side/ files, which " + std::to_string(shapes_with_side_files) +
           " of " + std::to_string(dataset_shapes) + " shapes have; only those " +
           std::to_string(shapes.size()) + " shapes are used";
  }
};

inline SideLabels side_labels(Workspace& workspace, const Manifest& dataset, int count,
                              const std::optional<SideRule>& fallback, MassType mass_type) {
  SideLabels result;
  result.dataset_shapes = dataset.shapes.size();
  std::vector<std::size_t> with_files;
  for (std::size_t i = 0; i < dataset.shapes.size(); ++i)
    if (!dataset.shapes[i].side_file.empty()) with_files.push_back(i);
  result.shapes_with_side_files = with_files.size();
  std::vector<std::size_t> candidates;
  if (!with_files.empty()) {
    result.source = "side_files";
    candidates = with_files;
  } else if (fallback) {
    result.source = "coordinate_rule";
    for (std::size_t i = 0; i < dataset.shapes.size(); ++i) candidates.push_back(i);
  } else {
    result.unavailable =
        dataset.name + ": no side labels: no shape has a side/ file and the table sets side_fallback: none";
    return result;
  }
  for (const std::size_t k : spread_indices(candidates.size(), count)) result.shapes.push_back(candidates[k]);
  if (result.shapes.size() < 2) {
    const std::size_t labelled = result.shapes.size();
    result.shapes.clear();
    result.unavailable = dataset.name + ": the side classifier needs side labels on at least 2 shapes, " +
                         std::to_string(labelled) + " " +
                         (result.source == "side_files" ? "has a side/ file" : "available");
    return result;
  }
  result.labels.resize(result.shapes.size());
  parallel_for(result.shapes.size(), [&](std::size_t k) {
    const std::size_t index = result.shapes[k];
    const ShapeEntry& shape = dataset.shapes[index];
    result.labels[k] = result.source == "side_files"
                           ? read_vertex_ints(dataset.folder / shape.side_file, shape.vertices)
                           : coordinate_side_labels(workspace, dataset, index, *fallback, mass_type);
  });
  return result;
}

// A table row's descriptors of `shapes`, or the text and reason to print instead: "n/a" when the
// dataset is absent, "not available: needs …" when an optional method is undefined here or its
// inputs (e.g. DINOv2 feature files) are missing. A missing input of a required method is rethrown.
struct RowDescriptors {
  std::map<std::size_t, Mat> by_shape;
  std::string unavailable_text;  // empty when available
  std::string reason;
  bool available() const { return unavailable_text.empty(); }
};

inline RowDescriptors row_descriptors(Workspace& workspace, const DatasetColumn& column,
                                      const ContractMethod& method, const std::vector<std::size_t>& shapes) {
  RowDescriptors row;
  if (!column.manifest) {
    row.unavailable_text = "n/a";
    row.reason = column.unavailable;
  } else if (!method.spec) {
    row.unavailable_text = not_available_text(method);
    row.reason = method.unavailable;
  } else {
    try {
      row.by_shape = shape_descriptors(workspace, *column.manifest, shapes, *method.spec, method.name);
    } catch (const DatasetError& error) {
      if (method.needs.empty()) throw;
      row.unavailable_text = not_available_text(method);
      row.reason = error.what();
    }
  }
  return row;
}

}  // namespace pr::experiments::contract
