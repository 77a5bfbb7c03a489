// tab:mechanism-probes: five probes that turn DGM's ranking shortfalls into testable statements.
// Rows: noisy heat-method fields (VLAD mAP clean vs best over a sigma grid), cross-shape alignment
// (the CSAS ordering of tab:csas-extended), the symmetry seed curve (side balanced accuracy of DGM
// local descriptors against k and the seed mode), negative raw heat responses (dataset fraction and
// vertexwise correlation with mesh-quality proxies) and decimated FAUST (50 % simplification with
// jitter: topology hashes and implicit vs heat-method DGM-VLAD).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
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
#include "retrieval/metrics.h"

namespace pr::experiments {

namespace {

std::string percent(double fraction) { return fmt::format("{:.1f}\\%", 100.0 * fraction); }
std::string sigma_text(double sigma) { return fmt::format("{:g}", sigma); }

const DatasetColumn* column_of_role(const std::vector<DatasetColumn>& columns, const std::string& role) {
  for (const auto& column : columns)
    if (column.role == role && column.manifest) return &column;
  return nullptr;
}

// The retrieval protocol on descriptors computed here (cached by their content hashes).
double encoder_map(Workspace& workspace, const std::vector<Mat>& locals, const Manifest& dataset,
                   const AggregationProtocol& protocol) {
  return run_retrieval(workspace, dataset, local_set_of(locals), protocol).scores.map;
}

// Meshes as one matrix for the cache: row 0 = (#V, #F, 0), then V, then F (as doubles).
Mat pack(const TriMesh& mesh) {
  Mat packed(1 + mesh.V.rows() + mesh.F.rows(), 3);
  packed.row(0) << static_cast<double>(mesh.V.rows()), static_cast<double>(mesh.F.rows()), 0.0;
  packed.middleRows(1, mesh.V.rows()) = mesh.V;
  packed.bottomRows(mesh.F.rows()) = mesh.F.cast<double>();
  return packed;
}
TriMesh unpack(const Mat& packed) {
  TriMesh mesh;
  const auto v = static_cast<Eigen::Index>(packed(0, 0)), f = static_cast<Eigen::Index>(packed(0, 1));
  mesh.V = packed.middleRows(1, v);
  mesh.F = packed.bottomRows(f).array().round().cast<int>();
  return mesh;
}
// Hash of the connectivity alone (the face list), so re-tessellations are told apart from poses.
std::string topology_hash(const TriMesh& mesh) {
  std::string bytes(reinterpret_cast<const char*>(mesh.F.data()), sizeof(int) * static_cast<std::size_t>(mesh.F.size()));
  return sha256_hex(bytes);
}

struct DecimationSetup {
  double vertex_fraction = 0.5;
  double jitter = 1e-4;
  std::uint64_t seed = 13;
};

// The decimated set: per shape, tiny normal jitter (noise perturbation, its own seed stream) and then
// quadric decimation to `vertex_fraction` of the vertices, centred and area-normalised. Cached.
std::vector<TriMesh> decimated_meshes(Workspace& workspace, const Manifest& dataset, const DecimationSetup& setup) {
  std::vector<TriMesh> meshes(dataset.shapes.size());
  Progress progress("decimating " + dataset.name, meshes.size(), "shapes");
  parallel_for(meshes.size(), [&](std::size_t i) {
    const ShapeGeometry& clean = workspace.geometry(dataset, i);
    const nlohmann::json config = {{"vertex_fraction", setup.vertex_fraction}, {"jitter", setup.jitter}, {"seed", setup.seed}};
    const std::string key = cache_key("probe-decimated-mesh", 1, config, {clean.hash});
    meshes[i] = unpack(workspace.cache().matrix("probe-decimated-mesh", key, [&] {
      const std::uint64_t own_seed = Rng(setup.seed).split(i).next_u64();
      TriMesh mesh = clean.mesh;
      if (setup.jitter > 0) mesh = apply_perturbation(mesh, Perturbation{PerturbationKind::noise, setup.jitter, own_seed});
      mesh = apply_perturbation(mesh, Perturbation{PerturbationKind::decimation, setup.vertex_fraction, own_seed});
      center_and_normalize_area(mesh);
      return pack(mesh);
    }));
    progress.tick();
  });
  return meshes;
}

// Local descriptors of meshes outside the dataset, cached under the same content key scheme as
// the workspace's perturbed descriptors (raw descriptor stage, keyed by the mesh hash).
std::vector<Mat> mesh_local_descriptors(Workspace& workspace, const std::vector<TriMesh>& meshes, const DescriptorSpec& spec,
                                        const std::string& label) {
  std::vector<Mat> locals(meshes.size());
  Progress progress(label, meshes.size(), "shapes");
  const std::string stage = "descriptor-" + to_string(spec.family);
  parallel_for(meshes.size(), [&](std::size_t i) {
    const std::string key = cache_key(stage, descriptor_stage_version(spec.family), spec.raw_key_json(), {mesh_hash(meshes[i])});
    const Mat raw = workspace.cache().matrix(stage, key, [&] {
      const ShapeGeometry g = make_geometry(meshes[i]);
      return compute_local_descriptor(g, spec);
    });
    locals[i] = normalize_shape_descriptor(raw, spec.normalization, label);
    progress.tick();
  });
  return locals;
}

}  // namespace

ExperimentOutput run_tab_mechanism_probes(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  const AggregationProtocol pooled = parse_aggregation(config["pooled_aggregation"]);

  // --- config ---
  const ConfigNode noisy = config["noisy_heat_method"];
  const DescriptorSpec heat_method = descriptor_from_method(context, noisy["method"]);
  noisy["method"].reject_unknown();
  if (heat_method.family != DescriptorFamily::dgm || heat_method.dgm.field != DgmField::heat_method_geodesic)
    noisy["method"].fail("needs a DGM descriptor with field heat_method_geodesic");
  const std::vector<double> sigmas = noisy["sigmas"].as_doubles();
  if (sigmas.empty()) noisy["sigmas"].fail("needs at least one sigma");
  for (double s : sigmas)
    if (!(s >= 0)) noisy["sigmas"].fail("every sigma must be >= 0");
  const auto noise_seed = static_cast<std::uint64_t>(noisy.get_int("seed", 13));
  noisy.reject_unknown();

  const ConfigNode alignment = config["cross_shape_alignment"];
  const std::string csas_label = alignment.get_string("table", "tab:csas-extended");
  const std::string csas_role = alignment.get_string("role", "faust_reg");
  const std::string csas_metric = alignment.get_string("metric", "csas_r2");
  alignment.reject_unknown();

  const ConfigNode symmetry = config["symmetry"];
  const std::string symmetry_role = symmetry["role"].as_string();
  const DescriptorSpec side_base = descriptor_from_method(context, symmetry["method"]);
  symmetry["method"].reject_unknown();
  if (side_base.family != DescriptorFamily::dgm) symmetry["method"].fail("needs a DGM descriptor");
  std::vector<int> seed_counts;
  for (double k : symmetry["seed_counts"].as_doubles()) seed_counts.push_back(static_cast<int>(k));
  if (seed_counts.size() < 2) symmetry["seed_counts"].fail("needs at least two k values (a curve)");
  for (int k : seed_counts)
    if (k < 1) symmetry["seed_counts"].fail("every k must be positive");
  std::vector<std::uint64_t> random_seeds;
  for (double s : symmetry["random_seeds"].as_doubles()) random_seeds.push_back(static_cast<std::uint64_t>(s));
  if (random_seeds.empty()) symmetry["random_seeds"].fail("needs at least one seed");
  const int side_shapes = static_cast<int>(symmetry.get_int("shapes", 20));
  SideOptions side_options;
  side_options.max_train_rows_per_shape = static_cast<int>(symmetry.get_int("max_train_rows_per_shape", 500));
  side_options.folds = static_cast<int>(symmetry.get_int("folds", 0));
  const double seed_frame_effect = symmetry.get_double("seed_frame_effect", 0.05);
  // The side-label rule of tab:symmetry-side (contract_common.h); absent = no fallback.
  const std::optional<contract::SideRule> side_fallback =
      symmetry.has("side_fallback") ? contract::read_side_rule(symmetry["side_fallback"]) : std::nullopt;
  symmetry.reject_unknown();

  const ConfigNode negative = config["negative_heat"];
  const DescriptorSpec implicit = descriptor_from_method(context, negative["method"]);
  negative["method"].reject_unknown();
  if (implicit.family != DescriptorFamily::dgm || implicit.dgm.field != DgmField::implicit_heat)
    negative["method"].fail("needs a DGM descriptor with the implicit heat field");
  const int correlation_shapes = static_cast<int>(negative.get_int("correlation_shapes", 8));
  const double near_zero = negative.get_double("near_zero", 0.2);
  negative.reject_unknown();

  const ConfigNode decimation = config["decimation"];
  const std::string decimation_role = decimation["role"].as_string();
  DecimationSetup setup;
  setup.vertex_fraction = decimation.get_double("vertex_fraction", 0.5);
  setup.jitter = decimation.get_double("jitter", 1e-4);
  setup.seed = static_cast<std::uint64_t>(decimation.get_int("seed", 13));
  if (!(setup.vertex_fraction > 0 && setup.vertex_fraction < 1)) decimation["vertex_fraction"].fail("must be in (0, 1)");
  if (!(setup.jitter >= 0)) decimation["jitter"].fail("must be >= 0");
  decimation.reject_unknown();

  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("aggregation", to_json(protocol));
  context.record.set("pooled_aggregation", to_json(pooled));

  Table table = paper_table(context);
  table.columns = {Column{"Probe", {}, "p{0.20\\linewidth}", false}, Column{"Result", {}, "p{0.27\\linewidth}", false},
                   Column{"Interpretation", {}, "p{0.41\\linewidth}", false}};
  const auto add_row = [&](const std::string& probe, const std::string& result, const std::string& interpretation) {
    Row row;
    row.cells = {Cell::text(probe), Cell::text(result), Cell::text(interpretation)};
    table.rows.push_back(std::move(row));
  };
  const auto available = [&] {
    std::vector<const DatasetColumn*> list;
    for (const auto& column : columns)
      if (column.manifest) list.push_back(&column);
    return list;
  }();

  // --- 1. Noisy heat-method fields ---
  {
    std::string result;
    for (const DatasetColumn* column : available) {
      const Manifest& dataset = *column->manifest;
      const auto map_of = [&](const DescriptorSpec& spec, const AggregationProtocol& p) {
        return run_retrieval(context.workspace, dataset, spec, p).scores.map;
      };
      const double clean = run_retrieval(context.workspace, dataset, heat_method, protocol).scores.map;
      const double clean_pooled = map_of(heat_method, pooled);
      double best = -1, best_sigma = 0, best_pooled = -1, best_pooled_sigma = 0;
      nlohmann::json per_sigma = nlohmann::json::object();
      for (double sigma : sigmas) {
        DescriptorSpec spec = heat_method;
        spec.dgm.noise_sigma = sigma;
        spec.dgm.noise_seed = noise_seed;
        const double map = run_retrieval(context.workspace, dataset, spec, protocol).scores.map;
        const double map_pooled = map_of(spec, pooled);
        per_sigma[sigma_text(sigma)] = {{"vlad", map}, {"pooled", map_pooled}};
        if (map > best) best = map, best_sigma = sigma;
        if (map_pooled > best_pooled) best_pooled = map_pooled, best_pooled_sigma = sigma;
      }
      result += fmt::format("{}{} heat-method VLAD {} from ${}$ to ${}$ mAP at $\\sigma={}$ (pooled ${}$ to ${}$ at $\\sigma={}$).",
                            result.empty() ? "" : " ", column->display, best > clean ? "improves" : "changes",
                            format_number(clean), format_number(best), sigma_text(best_sigma), format_number(clean_pooled),
                            format_number(best_pooled), sigma_text(best_pooled_sigma));
      // The implicit DGM under the same protocol: the gap the paper compares the noise gain with.
      const double implicit_map = run_retrieval(context.workspace, dataset, implicit, protocol).scores.map;
      record_value(output, published, *column, "noisy_heat_method",
                   {{"clean", clean}, {"best", best}, {"best_sigma", best_sigma}, {"clean_pooled", clean_pooled},
                    {"best_pooled", best_pooled}, {"best_pooled_sigma", best_pooled_sigma}, {"implicit_dgm", implicit_map},
                    {"gain", best - clean}, {"implicit_gap", implicit_map - clean}, {"map_by_sigma", per_sigma}});
    }
    // Interpretation: compare the noise gain with the implicit-vs-heat-method gap, per dataset.
    std::string comparison;
    bool gain_smaller_than_gap = !available.empty();
    for (const DatasetColumn* column : available) {
      const auto& r = output.values[column->role]["noisy_heat_method"]["reproduced"];
      const double gain = r["gain"].get<double>(), gap = r["implicit_gap"].get<double>();
      gain_smaller_than_gap = gain_smaller_than_gap && gain < gap;  // needs implicit DGM ahead at all
      comparison += fmt::format("{}{}: gain ${}$ vs implicit-DGM gap ${}$", comparison.empty() ? "" : "; ", column->display,
                                format_number(gain), format_number(gap));
    }
    add_row("Noisy heat-method fields", available.empty() ? "no dataset available" : result,
            available.empty() ? "n/a"
            : gain_smaller_than_gap
                ? "Small perturbations can improve precise distance fields, but the gain is much smaller than the gap to implicit DGM (" +
                      comparison + ").  Useful roughness is therefore structured, not arbitrary noise."
                : "Noise gains are not small against the implicit-DGM gap here (" + comparison +
                      "), so this probe does not separate structured from arbitrary roughness.");
  }

  // --- 2. Cross-shape alignment: the ordering of tab:csas-extended ---
  {
    std::string result, interpretation;
    try {
      const nlohmann::json csas = context.dependency_values(csas_label);
      if (!csas.contains(csas_role)) throw DatasetError(csas_label + " has no values for " + csas_role);
      std::vector<std::pair<double, std::string>> order;
      for (const auto& [name, entry] : csas[csas_role].items()) {
        const nlohmann::json& r = entry.contains("reproduced") ? entry["reproduced"] : entry;
        if (!r.is_object()) continue;
        if (r.contains(csas_metric) && r[csas_metric].is_number()) order.emplace_back(r[csas_metric].get<double>(), name);
      }
      if (order.empty()) throw DatasetError(csas_label + " records no '" + csas_metric + "' values for " + csas_role);
      std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      nlohmann::json recorded = nlohmann::json::object();
      for (const auto& [value, name] : order) {
        result += (result.empty() ? "" : ", ") + name + " $" + format_number(value) + "$";
        recorded[name] = value;
      }
      result = "Linear CSAS $R^2$, highest first: " + result + ".";
      const auto dgm = std::find_if(order.begin(), order.end(), [](const auto& e) { return e.second == "DGM"; });
      interpretation = dgm != order.end() && dgm - order.begin() >= static_cast<long>(order.size()) / 2
                           ? "DGM can be locally discriminative while violating the coordinate-comparability assumption used by "
                             "functional maps; CSAS diagnoses this interface independently of retrieval accuracy."
                           : "DGM is not among the least aligned descriptors here, so the coordinate-comparability reading is not supported.";
      output.values[csas_role]["cross_shape_alignment"] = {{"dataset", csas_role}, {"reproduced", recorded}, {"source", csas_label}};
    } catch (const StorageError&) {
      throw;  // a full disk ends the run, not just this row
    } catch (const std::exception& error) {
      log_warning(std::string("tab:mechanism-probes: cross-shape alignment row: ") + error.what());
      result = "not available: " + csas_label + " could not be run (" + std::string(error.what()) + ").";
      interpretation = "n/a";
      output.values["cross_shape_alignment"] = {{"unavailable", error.what()}};
    }
    add_row("Cross-shape alignment", result, interpretation);
  }

  // --- 3. Symmetry seed curve: side balanced accuracy vs k and seed mode ---
  {
    const DatasetColumn* column = column_of_role(columns, symmetry_role);
    std::optional<contract::SideLabels> sides;
    if (column) {
      sides = contract::side_labels(context.workspace, *column->manifest, side_shapes, side_fallback,
                                    MassType::barycentric);
      context.record.set("side_labels_" + column->role, sides->to_json(side_fallback));
      if (const std::string note = sides->note(column->name); !note.empty()) table.notes.push_back(note);
    }
    if (!column) {
      add_row("Symmetry seed curve", "n/a: dataset '" + symmetry_role + "' unavailable", "n/a");
    } else if (!sides->available()) {
      add_row("Symmetry seed curve", "n/a: " + sides->unavailable, "n/a");
      output.values[column->role]["symmetry_seed_curve"] = {{"unavailable", sides->unavailable}};
    } else {
      const Manifest& dataset = *column->manifest;
      const std::vector<std::size_t> shapes = sides->shapes;
      const auto& labels = sides->labels;
      const auto side_accuracy = [&](const DescriptorSpec& spec) {
        std::vector<Mat> locals(shapes.size());
        parallel_for(shapes.size(), [&](std::size_t s) {
          locals[s] = normalize_shape_descriptor(context.workspace.raw_local_descriptor(dataset, shapes[s], spec),
                                                 spec.normalization, "symmetry seed curve");
        });
        return cached_side_classifier(context.workspace, locals, labels, side_options).balanced_accuracy_mean;
      };
      const std::vector<std::pair<std::string, SeedMode>> modes = {{"euclidean_deterministic", SeedMode::euclidean_deterministic},
                                                                    {"euclidean_random", SeedMode::euclidean_random},
                                                                    {"geodesic_deterministic", SeedMode::geodesic_deterministic}};
      nlohmann::json curve = nlohmann::json::object();
      std::map<std::string, std::vector<double>> accuracy;
      Progress progress("symmetry seed curve on " + dataset.name, modes.size() * seed_counts.size(), "settings");
      for (const auto& [name, mode] : modes) {
        for (int k : seed_counts) {
          DescriptorSpec spec = side_base;
          spec.dgm.seed_mode = mode;
          spec.dgm.seed_count = k;
          double value = 0;
          if (mode == SeedMode::euclidean_random) {
            nlohmann::json repeats = nlohmann::json::array();
            for (std::uint64_t seed : random_seeds) {
              spec.dgm.random_seed = seed;
              repeats.push_back(side_accuracy(spec));
              value += repeats.back().get<double>();
            }
            value /= static_cast<double>(random_seeds.size());
            curve[name + "_repeats"][std::to_string(k)] = repeats;
          } else {
            value = side_accuracy(spec);
          }
          curve[name][std::to_string(k)] = value;
          accuracy[name].push_back(value);
          progress.tick();
        }
      }
      record_value(output, published, *column, "symmetry_seed_curve", curve);
      const std::size_t last = seed_counts.size() - 1;
      const auto at = [&](const std::string& mode, std::size_t i) { return format_number(accuracy[mode][i]); };
      // The k closest to 16 (the paper's "by k = 16" point), for the geodesic rise.
      std::size_t mid = 0;
      for (std::size_t i = 0; i < seed_counts.size(); ++i)
        if (std::abs(seed_counts[i] - 16) < std::abs(seed_counts[mid] - 16)) mid = i;
      const std::string result = fmt::format(
          "Side balanced accuracy at $k={}$ / $k={}$: Euclidean deterministic ${}$ / ${}$, Euclidean random (mean of {}) ${}$ / ${}$; "
          "geodesic seeds ${}$ at $k={}$, ${}$ at $k={}$ and ${}$ at $k={}$.",
          seed_counts[0], seed_counts[last], at("euclidean_deterministic", 0), at("euclidean_deterministic", last), random_seeds.size(),
          at("euclidean_random", 0), at("euclidean_random", last), at("geodesic_deterministic", 0), seed_counts[0],
          at("geodesic_deterministic", mid), seed_counts[mid], at("geodesic_deterministic", last), seed_counts[last]);
      // Seed-frame effect (largest spread across modes at one k) against the k effect (largest spread
      // over k within one mode).
      double mode_spread = 0, k_spread = 0;
      for (std::size_t i = 0; i < seed_counts.size(); ++i) {
        double lo = 1, hi = 0;
        for (const auto& [name, values] : accuracy) lo = std::min(lo, values[i]), hi = std::max(hi, values[i]);
        mode_spread = std::max(mode_spread, hi - lo);
      }
      for (const auto& [name, values] : accuracy)
        k_spread = std::max(k_spread, *std::max_element(values.begin(), values.end()) - *std::min_element(values.begin(), values.end()));
      output.values[column->role]["symmetry_seed_curve"]["reproduced"]["mode_spread"] = mode_spread;
      output.values[column->role]["symmetry_seed_curve"]["reproduced"]["k_spread"] = k_spread;
      const std::string spreads = fmt::format("the seed mode moves it by up to ${}$ at fixed $k$, $k$ by up to ${}$ within a mode",
                                              format_number(mode_spread), format_number(k_spread));
      add_row("Symmetry seed curve", result,
              mode_spread > seed_frame_effect ? "Symmetry information is a controllable design axis governed by the seed frame, not simply by the number of seeds (" +
                                       spreads + ")."
                                 : "The seed frame barely changes side information here (" + spreads + ").");
    }
  }

  // --- 4. Negative raw heat responses ---
  {
    std::string result, correlations_text;
    double largest_correlation = 0;
    for (const DatasetColumn* column : available) {
      const Manifest& dataset = *column->manifest;
      const std::vector<nlohmann::json> all_details = context.workspace.all_dgm_details(dataset, implicit);
      double fraction = 0;
      for (std::size_t i = 0; i < dataset.shapes.size(); ++i) {
        const nlohmann::json& details = all_details[i];
        const nlohmann::json& stats = details.at("raw_response_stats");
        double shape_fraction = 0;
        for (const auto& s : stats) shape_fraction += s.at("negative_fraction").get<double>();
        fraction += shape_fraction / static_cast<double>(stats.size());
      }
      fraction /= static_cast<double>(dataset.shapes.size());
      // Vertexwise: fraction of the vertex's seed × scale raw responses that are negative, against the
      // proxies, per shape; reported as the mean correlation over the shapes.
      const auto chosen = spread_indices(dataset.shapes.size(), correlation_shapes);
      const auto& names = vertex_quality_names();
      std::vector<std::vector<double>> correlation(names.size(), std::vector<double>(chosen.size()));
      parallel_for(chosen.size(), [&](std::size_t c) {
        const std::size_t index = chosen[c];
        // Cached per shape: keyed by the descriptor whose seeds and heat system it re-solves.
        const std::string key = cache_key("probe-negative-correlation", 1, {{"proxies", names}},
                                          {context.workspace.descriptor_key(dataset, index, implicit)});
        const Mat r = context.workspace.cache().matrix("probe-negative-correlation", key, [&] {
          const ShapeGeometry& g = context.workspace.geometry(dataset, index);
          const std::vector<int> seeds =
              context.workspace.dgm_details(dataset, index, implicit).at("seeds").get<std::vector<int>>();
          const HeatResponseSolver solver(g.L, g.mass(implicit.mass), implicit.dgm.heat);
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
        shown += fmt::format("{}${}$", p ? ", " : "", format_number(mean));
      }
      record_value(output, published, *column, "negative_heat", reproduced);
      result += fmt::format("{}Raw implicit responses are negative for ${}$ of {} samples", result.empty() ? "" : " ",
                            percent(fraction), column->display);
      result += "; vertexwise correlations with valence deviation, edge-length CV, aspect ratio and vertex area: " + shown + ".";
    }
    const std::string largest = fmt::format("largest $|r| = {}$", format_number(largest_correlation));
    add_row("Negative heat values", available.empty() ? "no dataset available" : result,
            available.empty() ? "n/a"
            : largest_correlation < near_zero
                ? "The sign pattern is not just a local bad-triangle artifact (" + largest +
                      ").  The practical ``heat'' response is a signed cotangent-resolvent signal."
                : "The sign pattern follows mesh quality in part (" + largest + "), so bad triangles contribute to it.");
    for (const DatasetColumn* column : available)
      output.values[column->role]["negative_heat"]["reproduced"]["largest_abs_correlation"] = largest_correlation;
  }

  // --- 5. Decimated FAUST ---
  {
    const DatasetColumn* column = column_of_role(columns, decimation_role);
    if (!column) {
      add_row("Decimated FAUST", "n/a: dataset '" + decimation_role + "' unavailable", "n/a");
    } else {
      const Manifest& dataset = *column->manifest;
      const std::vector<TriMesh> meshes = decimated_meshes(context.workspace, dataset, setup);
      std::set<std::string> topologies;
      double vertex_ratio = 0;
      for (std::size_t i = 0; i < meshes.size(); ++i) {
        topologies.insert(topology_hash(meshes[i]));
        vertex_ratio += static_cast<double>(meshes[i].num_vertices()) / dataset.shapes[i].vertices;
      }
      vertex_ratio /= static_cast<double>(meshes.size());
      std::set<std::string> clean_topologies;
      for (std::size_t i = 0; i < meshes.size(); ++i) clean_topologies.insert(topology_hash(context.workspace.geometry(dataset, i).mesh));
      const double implicit_map =
          encoder_map(context.workspace,
                      mesh_local_descriptors(context.workspace, meshes, implicit, "decimated implicit DGM"),
                      dataset, protocol);
      const double heat_method_map = encoder_map(
          context.workspace,
          mesh_local_descriptors(context.workspace, meshes, heat_method, "decimated heat-method DGM"),
          dataset, protocol);
      record_value(output, published, *column, "decimated",
                   {{"implicit_dgm", implicit_map}, {"heat_method", heat_method_map},
                    {"topology_hashes", topologies.size()}, {"clean_topology_hashes", clean_topologies.size()},
                    {"shapes", meshes.size()}, {"mean_vertex_ratio", vertex_ratio}});
      const std::string result = fmt::format(
          "After {}\\% simplification with random geometric jitter, implicit DGM-VLAD is ${}$ mAP while heat-method VLAD is ${}$; "
          "the simplified meshes have {} distinct topology hashes (clean: {}).",
          static_cast<int>(std::lround(100 * (1 - setup.vertex_fraction))), format_number(implicit_map), format_number(heat_method_map),
          topologies.size(), clean_topologies.size());
      add_row("Decimated FAUST", result,
              implicit_map > heat_method_map
                  ? "The implicit-field advantage is not explained solely by the original shared FAUST tessellation, although "
                    "benchmark homogeneity still affects the magnitude of the effect."
                  : "After re-tessellation the implicit field no longer beats the heat-method field, so the shared tessellation "
                    "may explain the implicit-field advantage.");
    }
  }

  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
