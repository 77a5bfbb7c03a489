// tab:mechanism-probes: five probes that turn DGM's ranking shortfalls into testable statements.
// Rows: noisy heat-method fields (VLAD mAP clean vs best over a sigma grid), cross-shape alignment
// (the CSAS ordering of tab:csas-extended), the symmetry seed curve (side balanced accuracy of DGM
// local descriptors against k and the seed mode), negative raw heat responses (dataset fraction and
// vertexwise correlation with mesh-quality proxies) and decimated FAUST (50 % simplification with
// jitter: topology hashes and implicit vs heat-method DGM-VLAD). Each probe is one function below
// returning its row; the interpretation sentences are the config's (`interpretation:` per probe).
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "common.h"
#include "contract_common.h"
#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "diagnostics/mesh_quality.h"
#include "diagnostics/side_classifier.h"
#include "experiments.h"
#include "fields/heat_response.h"
#include "mesh/geometry.h"
#include "repro/stages.h"
#include "retrieval/metrics.h"

namespace pr::experiments {

namespace {

std::string sigma_text(double sigma) { return fmt::format("{:g}", sigma); }

const DatasetColumn* column_of_role(const std::vector<DatasetColumn>& columns, const std::string& role) {
  for (const auto& column : columns)
    if (column.role == role && column.manifest) return &column;
  return nullptr;
}

// ---- Configuration ----

struct NoisySetup {
  DescriptorSpec heat_method;  // heat-method-geodesic DGM whose distance columns get noise
  std::vector<double> sigmas;
  std::uint64_t seed = 13;
  Interpretation reading;
};

struct AlignmentSetup {
  std::string table = "tab:csas-extended";  // whose record holds the CSAS values
  std::string role = "faust_reg";
  std::string metric = "csas_r2";  // the record key ranked
  Interpretation reading;
};

struct SymmetrySetup {
  std::string role;
  DescriptorSpec base;  // DGM; seed mode and count are varied
  std::vector<int> seed_counts;
  std::vector<std::uint64_t> random_seeds;  // euclidean_random repeats
  int shapes = 20;
  SideOptions side_options;
  double seed_frame_effect = 0.05;  // a larger across-mode spread at fixed k reads as a seed-frame effect
  std::optional<contract::SideRule> side_fallback;  // tab:symmetry-side's rule; absent = no fallback
  Interpretation reading;
};

struct NegativeSetup {
  DescriptorSpec implicit;  // implicit-heat DGM (Eq. 1)
  int correlation_shapes = 8;
  double near_zero = 0.2;  // largest |r| below this reads as "not a mesh-quality artifact"
  Interpretation reading;
};

struct DecimationSetup {
  std::string role;
  double vertex_fraction = 0.5;
  double jitter = 1e-4;
  std::uint64_t seed = 13;
  Interpretation reading;
};

struct ProbeSetup {
  AggregationProtocol protocol, pooled;
  NoisySetup noisy;
  AlignmentSetup alignment;
  SymmetrySetup symmetry;
  NegativeSetup negative;
  DecimationSetup decimation;
};

NoisySetup read_noisy(ExperimentContext& context, const ConfigNode& node) {
  NoisySetup s;
  s.heat_method = descriptor_from_method(context, node["method"]);
  node["method"].reject_unknown();
  if (s.heat_method.family() != DescriptorFamily::dgm ||
      s.heat_method.dgm().field != DgmField::heat_method_geodesic)
    node["method"].fail("needs a DGM descriptor with field heat_method_geodesic");
  s.sigmas = node["sigmas"].as_doubles();
  if (s.sigmas.empty()) node["sigmas"].fail("needs at least one sigma");
  for (double sigma : s.sigmas)
    if (!(sigma >= 0)) node["sigmas"].fail("every sigma must be >= 0");
  s.seed = static_cast<std::uint64_t>(node.get_int("seed", 13));
  s.reading = read_interpretation(node["interpretation"], {"comparison"});
  node.reject_unknown();
  return s;
}

AlignmentSetup read_alignment(const ConfigNode& node) {
  AlignmentSetup s;
  s.table = node.get_string("table", s.table);
  s.role = node.get_string("role", s.role);
  s.metric = node.get_string("metric", s.metric);
  s.reading = read_interpretation(node["interpretation"], {});
  node.reject_unknown();
  return s;
}

SymmetrySetup read_symmetry(ExperimentContext& context, const ConfigNode& node) {
  SymmetrySetup s;
  s.role = node["role"].as_string();
  s.base = descriptor_from_method(context, node["method"]);
  node["method"].reject_unknown();
  if (s.base.family() != DescriptorFamily::dgm) node["method"].fail("needs a DGM descriptor");
  for (double k : node["seed_counts"].as_doubles()) s.seed_counts.push_back(static_cast<int>(k));
  if (s.seed_counts.size() < 2) node["seed_counts"].fail("needs at least two k values (a curve)");
  for (int k : s.seed_counts)
    if (k < 1) node["seed_counts"].fail("every k must be positive");
  for (double seed : node["random_seeds"].as_doubles())
    s.random_seeds.push_back(static_cast<std::uint64_t>(seed));
  if (s.random_seeds.empty()) node["random_seeds"].fail("needs at least one seed");
  s.shapes = static_cast<int>(node.get_int("shapes", 20));
  s.side_options.max_train_rows_per_shape = static_cast<int>(node.get_int("max_train_rows_per_shape", 500));
  s.side_options.folds = static_cast<int>(node.get_int("folds", 0));
  s.seed_frame_effect = node.get_double("seed_frame_effect", 0.05);
  if (node.has("side_fallback")) s.side_fallback = contract::read_side_rule(node["side_fallback"]);
  s.reading = read_interpretation(node["interpretation"], {"spreads"});
  node.reject_unknown();
  return s;
}

NegativeSetup read_negative(ExperimentContext& context, const ConfigNode& node) {
  NegativeSetup s;
  s.implicit = descriptor_from_method(context, node["method"]);
  node["method"].reject_unknown();
  if (s.implicit.family() != DescriptorFamily::dgm || s.implicit.dgm().field != DgmField::implicit_heat)
    node["method"].fail("needs a DGM descriptor with the implicit heat field");
  s.correlation_shapes = static_cast<int>(node.get_int("correlation_shapes", 8));
  s.near_zero = node.get_double("near_zero", 0.2);
  s.reading = read_interpretation(node["interpretation"], {"largest"});
  node.reject_unknown();
  return s;
}

DecimationSetup read_decimation(const ConfigNode& node) {
  DecimationSetup s;
  s.role = node["role"].as_string();
  s.vertex_fraction = node.get_double("vertex_fraction", 0.5);
  s.jitter = node.get_double("jitter", 1e-4);
  s.seed = static_cast<std::uint64_t>(node.get_int("seed", 13));
  if (!(s.vertex_fraction > 0 && s.vertex_fraction < 1)) node["vertex_fraction"].fail("must be in (0, 1)");
  if (!(s.jitter >= 0)) node["jitter"].fail("must be >= 0");
  s.reading = read_interpretation(node["interpretation"], {});
  node.reject_unknown();
  return s;
}

ProbeSetup read_setup(ExperimentContext& context, const ConfigNode& config) {
  ProbeSetup s;
  s.protocol = parse_aggregation(config["aggregation"]);
  s.pooled = parse_aggregation(config["pooled_aggregation"]);
  s.noisy = read_noisy(context, config["noisy_heat_method"]);
  s.alignment = read_alignment(config["cross_shape_alignment"]);
  s.symmetry = read_symmetry(context, config["symmetry"]);
  s.negative = read_negative(context, config["negative_heat"]);
  s.decimation = read_decimation(config["decimation"]);
  return s;
}

// ---- The probes: each returns its table row and records its values ----

struct ProbeRow {
  std::string result;
  std::string interpretation = "n/a";
};

// Shared by every probe: the run's output, the published values, the available dataset columns.
struct ProbeRun {
  ExperimentContext& context;
  ExperimentOutput& output;
  const nlohmann::json& published;
  const std::vector<DatasetColumn>& columns;
  std::vector<const DatasetColumn*> available;
};

// 1. Heat-method DGM with noise on its distance columns: VLAD (and pooled) mAP clean vs the best
// sigma, against the implicit-vs-heat-method gap.
ProbeRow noisy_heat_method_probe(ProbeRun& run, const ProbeSetup& setup) {
  Workspace& workspace = run.context.workspace;
  const NoisySetup& noisy = setup.noisy;
  std::string result, comparison;
  bool gain_smaller_than_gap = !run.available.empty();  // needs implicit DGM ahead at all
  for (const DatasetColumn* column : run.available) {
    const Manifest& dataset = *column->manifest;
    const auto map_of = [&](const DescriptorSpec& spec, const AggregationProtocol& p) {
      return run_retrieval(workspace, dataset, spec, p).scores.map;
    };
    const double clean = map_of(noisy.heat_method, setup.protocol);
    const double clean_pooled = map_of(noisy.heat_method, setup.pooled);
    double best = -1, best_sigma = 0, best_pooled = -1, best_pooled_sigma = 0;
    nlohmann::json per_sigma = nlohmann::json::object();
    for (double sigma : noisy.sigmas) {
      DescriptorSpec spec = noisy.heat_method;
      spec.dgm().noise_sigma = sigma;
      spec.dgm().noise_seed = noisy.seed;
      const double map = map_of(spec, setup.protocol);
      const double map_pooled = map_of(spec, setup.pooled);
      per_sigma[sigma_text(sigma)] = {{"vlad", map}, {"pooled", map_pooled}};
      if (map > best) best = map, best_sigma = sigma;
      if (map_pooled > best_pooled) best_pooled = map_pooled, best_pooled_sigma = sigma;
    }
    result +=
        fmt::format("{}{} heat-method VLAD {} from {} to {} mAP at {} (pooled {} to {} at {}).",
                    result.empty() ? "" : " ", column->display, best > clean ? "improves" : "changes",
                    inline_number(clean), inline_number(best),
                    inline_math("\\sigma=" + sigma_text(best_sigma)), inline_number(clean_pooled),
                    inline_number(best_pooled), inline_math("\\sigma=" + sigma_text(best_pooled_sigma)));
    // The implicit DGM under the same protocol: the gap the paper compares the noise gain with.
    const double implicit_map = map_of(setup.negative.implicit, setup.protocol);
    const double gain = best - clean, gap = implicit_map - clean;
    record_value(run.output, run.published, *column, "noisy_heat_method",
                 {{"clean", clean},
                  {"best", best},
                  {"best_sigma", best_sigma},
                  {"clean_pooled", clean_pooled},
                  {"best_pooled", best_pooled},
                  {"best_pooled_sigma", best_pooled_sigma},
                  {"implicit_dgm", implicit_map},
                  {"gain", gain},
                  {"implicit_gap", gap},
                  {"map_by_sigma", per_sigma}});
    gain_smaller_than_gap = gain_smaller_than_gap && gain < gap;
    comparison += fmt::format("{}{}: gain {} vs implicit-DGM gap {}", comparison.empty() ? "" : "; ",
                              column->display, inline_number(gain), inline_number(gap));
  }
  if (run.available.empty()) return {"no dataset available"};
  return {result, noisy.reading.say(gain_smaller_than_gap, {{"comparison", comparison}})};
}

// 2. The descriptors of tab:csas-extended ordered by their linear CSAS R^2 (run as a dependency);
// the paper's reading holds when DGM is in the less aligned half.
ProbeRow cross_shape_alignment_probe(ProbeRun& run, const ProbeSetup& setup) {
  const AlignmentSetup& alignment = setup.alignment;
  try {
    const RecordView csas(run.context.dependency_values(alignment.table));
    if (!csas.has(alignment.role))
      throw DatasetError(alignment.table + " has no values for " + alignment.role);
    std::vector<std::pair<double, std::string>> order;
    for (const std::string& name : csas.rows(alignment.role))
      if (auto value = csas.number(alignment.role, name, {alignment.metric}))
        order.emplace_back(*value, name);
    if (order.empty())
      throw DatasetError(alignment.table + " records no '" + alignment.metric + "' values for " +
                         alignment.role);
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string result;
    nlohmann::json recorded = nlohmann::json::object();
    for (const auto& [value, name] : order) {
      result += (result.empty() ? "" : ", ") + name + " " + inline_number(value);
      recorded[name] = value;
    }
    const auto dgm =
        std::find_if(order.begin(), order.end(), [](const auto& e) { return e.second == "DGM"; });
    const bool dgm_less_aligned =
        dgm != order.end() && dgm - order.begin() >= static_cast<long>(order.size()) / 2;
    run.output.values[alignment.role]["cross_shape_alignment"] = {
        {"dataset", alignment.role}, {"reproduced", recorded}, {"source", alignment.table}};
    return {"Linear CSAS " + inline_math("R^2") + ", highest first: " + result + ".",
            alignment.reading.say(dgm_less_aligned, {})};
  } catch (const StorageError&) {
    throw;  // a full disk ends the run, not just this row
  } catch (const std::exception& error) {
    log_warning(std::string("tab:mechanism-probes: cross-shape alignment row: ") + error.what());
    run.output.values["cross_shape_alignment"] = {{"unavailable", error.what()}};
    return {"not available: " + alignment.table + " could not be run (" + std::string(error.what()) + ")."};
  }
}

// Side balanced accuracy per seed mode and k (euclidean_random: the mean over the random seeds).
using SeedCurve = std::map<std::string, std::vector<double>>;

SeedCurve side_accuracy_curve(ProbeRun& run, const SymmetrySetup& symmetry, const Manifest& dataset,
                              const contract::SideLabels& sides, nlohmann::json& curve) {
  Workspace& workspace = run.context.workspace;
  const auto side_accuracy = [&](const DescriptorSpec& spec) {
    std::vector<Mat> locals(sides.shapes.size());
    parallel_for(sides.shapes.size(), [&](std::size_t s) {
      locals[s] = normalize_shape_descriptor(workspace.raw_local_descriptor(dataset, sides.shapes[s], spec),
                                             spec.normalization, "symmetry seed curve");
    });
    return cached_side_classifier(workspace, locals, sides.labels, symmetry.side_options)
        .balanced_accuracy_mean;
  };
  const std::vector<std::pair<std::string, SeedMode>> modes = {
      {"euclidean_deterministic", SeedMode::euclidean_deterministic},
      {"euclidean_random", SeedMode::euclidean_random},
      {"geodesic_deterministic", SeedMode::geodesic_deterministic}};
  SeedCurve accuracy;
  Progress progress("symmetry seed curve on " + dataset.name, modes.size() * symmetry.seed_counts.size(),
                    "settings");
  for (const auto& [name, mode] : modes) {
    for (int k : symmetry.seed_counts) {
      DescriptorSpec spec = symmetry.base;
      spec.dgm().seed_mode = mode;
      spec.dgm().seed_count = k;
      double value = 0;
      if (mode == SeedMode::euclidean_random) {
        nlohmann::json repeats = nlohmann::json::array();
        for (std::uint64_t seed : symmetry.random_seeds) {
          spec.dgm().random_seed = seed;
          repeats.push_back(side_accuracy(spec));
          value += repeats.back().get<double>();
        }
        value /= static_cast<double>(symmetry.random_seeds.size());
        curve[name + "_repeats"][std::to_string(k)] = repeats;
      } else {
        value = side_accuracy(spec);
      }
      curve[name][std::to_string(k)] = value;
      accuracy[name].push_back(value);
      progress.tick();
    }
  }
  return accuracy;
}

// 3. Side balanced accuracy of DGM against k and the seed mode; the seed frame matters when the
// largest spread across modes at one k exceeds seed_frame_effect.
ProbeRow symmetry_seed_curve_probe(ProbeRun& run, const ProbeSetup& setup, Table& table) {
  const SymmetrySetup& symmetry = setup.symmetry;
  const DatasetColumn* column = column_of_role(run.columns, symmetry.role);
  if (!column) return {"n/a: dataset '" + symmetry.role + "' unavailable"};
  const contract::SideLabels sides =
      contract::side_labels(run.context.workspace, *column->manifest, symmetry.shapes, symmetry.side_fallback,
                            MassType::barycentric);
  run.context.record.set("side_labels_" + column->role, sides.to_json(symmetry.side_fallback));
  if (const std::string note = sides.note(column->name); !note.empty()) table.notes.push_back(note);
  if (!sides.available()) {
    run.output.values[column->role]["symmetry_seed_curve"] = {{"unavailable", sides.unavailable}};
    return {"n/a: " + sides.unavailable};
  }
  const std::vector<int>& ks = symmetry.seed_counts;
  nlohmann::json curve = nlohmann::json::object();
  SeedCurve accuracy = side_accuracy_curve(run, symmetry, *column->manifest, sides, curve);
  record_value(run.output, run.published, *column, "symmetry_seed_curve", curve);
  const std::size_t last = ks.size() - 1;
  const auto at = [&](const std::string& mode, std::size_t i) { return inline_number(accuracy[mode][i]); };
  const auto k_is = [](int k) { return inline_math("k=" + std::to_string(k)); };
  // The k closest to 16 (the paper's "by k = 16" point), for the geodesic rise.
  std::size_t mid = 0;
  for (std::size_t i = 0; i < ks.size(); ++i)
    if (std::abs(ks[i] - 16) < std::abs(ks[mid] - 16)) mid = i;
  const std::string result = fmt::format(
      "Side balanced accuracy at {} / {}: Euclidean deterministic {} / {}, Euclidean random (mean of {}) {} "
      "/ "
      "{}; geodesic seeds {} at {}, {} at {} and {} at {}.",
      k_is(ks[0]), k_is(ks[last]), at("euclidean_deterministic", 0), at("euclidean_deterministic", last),
      symmetry.random_seeds.size(), at("euclidean_random", 0), at("euclidean_random", last),
      at("geodesic_deterministic", 0), k_is(ks[0]), at("geodesic_deterministic", mid), k_is(ks[mid]),
      at("geodesic_deterministic", last), k_is(ks[last]));
  // Seed-frame effect (largest spread across modes at one k) against the k effect (largest spread
  // over k within one mode).
  double mode_spread = 0, k_spread = 0;
  for (std::size_t i = 0; i < ks.size(); ++i) {
    double lo = 1, hi = 0;
    for (const auto& [name, values] : accuracy) lo = std::min(lo, values[i]), hi = std::max(hi, values[i]);
    mode_spread = std::max(mode_spread, hi - lo);
  }
  for (const auto& [name, values] : accuracy)
    k_spread = std::max(k_spread, *std::max_element(values.begin(), values.end()) -
                                      *std::min_element(values.begin(), values.end()));
  nlohmann::json& reproduced = run.output.values[column->role]["symmetry_seed_curve"]["reproduced"];
  reproduced["mode_spread"] = mode_spread;
  reproduced["k_spread"] = k_spread;
  const std::string spreads =
      fmt::format("the seed mode moves it by up to {} at fixed {}, {} by up to {} within a mode",
                  inline_number(mode_spread), inline_math("k"), inline_math("k"), inline_number(k_spread));
  return {result, symmetry.reading.say(mode_spread > symmetry.seed_frame_effect, {{"spreads", spreads}})};
}

// Per-shape Pearson correlation of each vertex's negative fraction (over its seed × scale raw
// responses) with each mesh-quality proxy; cached per shape, keyed by the descriptor whose seeds
// and heat system it re-solves.
Mat negative_fraction_correlations(Workspace& workspace, const Manifest& dataset, std::size_t index,
                                   const DescriptorSpec& implicit) {
  const auto& names = vertex_quality_names();
  const std::string key = cache_key("probe-negative-correlation", 1, {{"proxies", names}},
                                    {workspace.descriptor_key(dataset, index, implicit)});
  return workspace.cache().matrix("probe-negative-correlation", key, [&] {
    const ShapeGeometry& g = workspace.geometry(dataset, index);
    const std::vector<int> seeds = workspace.dgm_details(dataset, index, implicit).seeds;
    const HeatResponseSolver solver(g.L, g.mass(implicit.mass), implicit.dgm().heat);
    Vec negative = Vec::Zero(g.mesh.num_vertices());
    for (int j = 0; j < solver.num_scales(); ++j)
      negative += (solver.raw_responses(j, seeds).array() < 0).cast<double>().rowwise().sum().matrix();
    negative /= static_cast<double>(seeds.size()) * solver.num_scales();
    const VertexQuality quality = vertex_quality(g.mesh);
    Mat out(static_cast<Eigen::Index>(names.size()), 1);
    for (std::size_t p = 0; p < names.size(); ++p)
      out(static_cast<Eigen::Index>(p), 0) =
          pearson_correlation(negative, vertex_quality_column(quality, names[p]));
    return out;
  });
}

// 4. The fraction of raw Eq. 1 responses below zero over the dataset, and how far the vertexwise
// negative fraction follows mesh quality (largest mean |r| below near_zero: it does not).
ProbeRow negative_heat_probe(ProbeRun& run, const ProbeSetup& setup) {
  Workspace& workspace = run.context.workspace;
  const NegativeSetup& negative = setup.negative;
  std::string result;
  double largest_correlation = 0;
  for (const DatasetColumn* column : run.available) {
    const Manifest& dataset = *column->manifest;
    double fraction = 0;
    for (const DgmDetails& details : workspace.all_dgm_details(dataset, negative.implicit))
      fraction += mean_negative_fraction(details);
    fraction /= static_cast<double>(dataset.shapes.size());
    const auto chosen = spread_indices(dataset.shapes.size(), negative.correlation_shapes);
    const auto& names = vertex_quality_names();
    std::vector<std::vector<double>> correlation(names.size(), std::vector<double>(chosen.size()));
    parallel_for(chosen.size(), [&](std::size_t c) {
      const Mat r = negative_fraction_correlations(workspace, dataset, chosen[c], negative.implicit);
      for (std::size_t p = 0; p < names.size(); ++p) correlation[p][c] = r(static_cast<Eigen::Index>(p), 0);
    });
    nlohmann::json reproduced = {{"negative_fraction", fraction}, {"correlation_shapes", chosen.size()}};
    std::string shown;
    for (std::size_t p = 0; p < names.size(); ++p) {
      double mean = 0;
      for (double r : correlation[p]) mean += r;
      mean /= static_cast<double>(chosen.size());
      reproduced["correlation"][names[p]] = mean;
      reproduced["correlation_per_shape"][names[p]] = correlation[p];
      largest_correlation = std::max(largest_correlation, std::abs(mean));
      shown += (p ? ", " : "") + inline_number(mean);
    }
    record_value(run.output, run.published, *column, "negative_heat", reproduced);
    result += fmt::format("{}Raw implicit responses are negative for {} of {} samples",
                          result.empty() ? "" : " ", inline_percent(fraction), column->display);
    result +=
        "; vertexwise correlations with valence deviation, edge-length CV, aspect ratio and vertex area: " +
        shown + ".";
  }
  for (const DatasetColumn* column : run.available)
    run.output.values[column->role]["negative_heat"]["reproduced"]["largest_abs_correlation"] =
        largest_correlation;
  if (run.available.empty()) return {"no dataset available"};
  const std::string largest = "largest " + inline_math("|r| = " + format_number(largest_correlation));
  return {result, negative.reading.say(largest_correlation < negative.near_zero, {{"largest", largest}})};
}

// Hash of the connectivity alone (the face list), so re-tessellations are told apart from poses.
std::string topology_hash(const TriMesh& mesh) {
  std::string bytes(reinterpret_cast<const char*>(mesh.F.data()),
                    sizeof(int) * static_cast<std::size_t>(mesh.F.size()));
  return sha256_hex(bytes);
}

// The decimated set: per shape, tiny normal jitter then quadric decimation to `vertex_fraction` of
// the vertices (one composite perturbation, the shape's own seed stream), centred and
// area-normalised. Cached.
std::vector<TriMesh> decimated_meshes(Workspace& workspace, const Manifest& dataset,
                                      const DecimationSetup& setup) {
  std::vector<TriMesh> meshes(dataset.shapes.size());
  Progress progress("decimating " + dataset.name, meshes.size(), "shapes");
  parallel_for(meshes.size(), [&](std::size_t i) {
    const ShapeGeometry& clean = workspace.geometry(dataset, i);
    const nlohmann::json config = {
        {"vertex_fraction", setup.vertex_fraction}, {"jitter", setup.jitter}, {"seed", setup.seed}};
    const std::string key = cache_key(stages::kProbeDecimatedMesh, 1, config, {clean.hash});
    meshes[i] = workspace.cache().mesh(stages::kProbeDecimatedMesh, key, [&] {
      const std::uint64_t own_seed = Rng(setup.seed).split(i).next_u64();
      TriMesh mesh = apply_perturbations(
          clean.mesh, {Perturbation{PerturbationKind::noise, setup.jitter, own_seed},
                       Perturbation{PerturbationKind::decimation, setup.vertex_fraction, own_seed}});
      center_and_normalize_area(mesh);
      return mesh;
    });
    progress.tick();
  });
  return meshes;
}

// Local descriptors of meshes outside the dataset, cached under the same content key scheme as
// the workspace's perturbed descriptors (raw descriptor stage, keyed by the mesh hash).
std::vector<Mat> mesh_local_descriptors(Workspace& workspace, const std::vector<TriMesh>& meshes,
                                        const DescriptorSpec& spec, const std::string& label) {
  std::vector<Mat> locals(meshes.size());
  Progress progress(label, meshes.size(), "shapes");
  const std::string stage = descriptor_stage(spec.family());
  parallel_for(meshes.size(), [&](std::size_t i) {
    const std::string key = cache_key(stage, spec.stage_version(),
                                      spec.raw_key_json(meshes[i].num_vertices()), {mesh_hash(meshes[i])});
    const Mat raw = workspace.cache().matrix(stage, key, [&] {
      const ShapeGeometry g = make_geometry(meshes[i]);
      return compute_local_descriptor(g, spec);
    });
    locals[i] = normalize_shape_descriptor(raw, spec.normalization, label);
    progress.tick();
  });
  return locals;
}

// 5. Implicit vs heat-method DGM-VLAD on the decimated set (codebook fitted on it); the shared
// tessellation does not explain the implicit-field advantage when implicit DGM still wins.
ProbeRow decimation_probe(ProbeRun& run, const ProbeSetup& setup) {
  Workspace& workspace = run.context.workspace;
  const DecimationSetup& decimation = setup.decimation;
  const DatasetColumn* column = column_of_role(run.columns, decimation.role);
  if (!column) return {"n/a: dataset '" + decimation.role + "' unavailable"};
  const Manifest& dataset = *column->manifest;
  const std::vector<TriMesh> meshes = decimated_meshes(workspace, dataset, decimation);
  std::set<std::string> topologies, clean_topologies;
  double vertex_ratio = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    topologies.insert(topology_hash(meshes[i]));
    vertex_ratio += static_cast<double>(meshes[i].num_vertices()) / dataset.shapes[i].vertices;
  }
  vertex_ratio /= static_cast<double>(meshes.size());
  for (std::size_t i = 0; i < meshes.size(); ++i)
    clean_topologies.insert(topology_hash(workspace.geometry(dataset, i).mesh));
  // The retrieval protocol on descriptors computed here (cached by their content hashes).
  const auto map_of = [&](const DescriptorSpec& spec, const std::string& label) {
    const LocalSet locals = local_set_of(mesh_local_descriptors(workspace, meshes, spec, label));
    return run_retrieval(workspace, dataset, locals, setup.protocol).scores.map;
  };
  const double implicit_map = map_of(setup.negative.implicit, "decimated implicit DGM");
  const double heat_method_map = map_of(setup.noisy.heat_method, "decimated heat-method DGM");
  record_value(run.output, run.published, *column, "decimated",
               {{"implicit_dgm", implicit_map},
                {"heat_method", heat_method_map},
                {"topology_hashes", topologies.size()},
                {"clean_topology_hashes", clean_topologies.size()},
                {"shapes", meshes.size()},
                {"mean_vertex_ratio", vertex_ratio}});
  const std::string result = fmt::format(
      "After {} simplification with random geometric jitter, implicit DGM-VLAD is {} mAP while heat-method "
      "VLAD is {}; the simplified meshes have {} distinct topology hashes (clean: {}).",
      format_percent(1 - decimation.vertex_fraction, 0), inline_number(implicit_map),
      inline_number(heat_method_map), topologies.size(), clean_topologies.size());
  return {result, decimation.reading.say(implicit_map > heat_method_map, {})};
}

}  // namespace

ExperimentOutput run_tab_mechanism_probes(ExperimentContext& context) {
  auto columns = read_dataset_columns(context, context.config["datasets"]);
  const ProbeSetup setup = read_setup(context, context.config);
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("aggregation", to_json(setup.protocol));
  context.record.set("pooled_aggregation", to_json(setup.pooled));

  Table table = paper_table(context);
  table.columns = {Column::paragraph("Probe", 0.20), Column::paragraph("Result", 0.27),
                   Column::paragraph("Interpretation", 0.41)};
  ProbeRun run{context, output, published, columns, {}};
  for (const auto& column : columns)
    if (column.manifest) run.available.push_back(&column);
  const auto add_row = [&](const std::string& probe, const ProbeRow& row) {
    Row table_row;
    table_row.cells = {Cell::text(probe), Cell::text(row.result), Cell::text(row.interpretation)};
    table.rows.push_back(std::move(table_row));
  };
  add_row("Noisy heat-method fields", noisy_heat_method_probe(run, setup));
  add_row("Cross-shape alignment", cross_shape_alignment_probe(run, setup));
  add_row("Symmetry seed curve", symmetry_seed_curve_probe(run, setup, table));
  add_row("Negative heat values", negative_heat_probe(run, setup));
  add_row("Decimated FAUST", decimation_probe(run, setup));
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
