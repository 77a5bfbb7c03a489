// tab:seed-permutation: vertex-reordering stability of DGM per seed mode (paper, "Seed stability
// protocol": "recomputing descriptors after a random permutation and aligning local descriptors back
// to the original order"). Per shape: renumber the vertices, recompute the local descriptor from
// scratch, align it back, and compare it and its global code with the original ones.
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "common.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "experiments.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {

namespace {

const std::vector<std::string> kSeedModes = {"euclidean_deterministic", "euclidean_random",
                                             "geodesic_deterministic"};

// New vertex i is old vertex perm[i]; faces are renumbered to follow, so the surface is unchanged.
TriMesh renumber_vertices(const TriMesh& mesh, const std::vector<int>& perm) {
  std::vector<int> old_to_new(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i)
    old_to_new[static_cast<std::size_t>(perm[i])] = static_cast<int>(i);
  TriMesh out;
  out.V.resize(mesh.V.rows(), 3);
  for (std::size_t i = 0; i < perm.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(perm[i]);
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = old_to_new[static_cast<std::size_t>(mesh.F(f, c))];
  return out;
}

double cosine(const Vec& a, const Vec& b) {
  const double denominator = a.norm() * b.norm();
  return denominator > 0 ? a.dot(b) / denominator : 0.0;
}

struct ShapeCheck {
  double global_cosine = 0;
  double local_relative_l2 = 0;
};

}  // namespace

ExperimentOutput run_tab_seed_permutation(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const ConfigNode base = config["descriptor"];
  const DescriptorSpec base_spec = descriptor_from_method(context, base);
  base.allow({"with"});
  base.reject_unknown();
  if (base_spec.family() != DescriptorFamily::dgm) base.fail("must be a DGM descriptor");
  if (base_spec.normalization != NormalizationScope::per_shape &&
      base_spec.normalization != NormalizationScope::none)
    base.fail(
        "normalisation must be per_shape or none (a dataset-fitted normalisation is not a per-shape check)");
  const std::vector<std::string> modes = config["modes"].as_strings();
  if (modes.empty()) config["modes"].fail("needs at least one seed mode");
  std::vector<DescriptorSpec> specs;
  for (const auto& mode : modes) {
    bool known = false;
    for (const auto& m : kSeedModes) known = known || m == mode;
    if (!known)
      config["modes"].fail("unknown seed mode '" + mode +
                           "' (euclidean_deterministic, euclidean_random, geodesic_deterministic)");
    nlohmann::json method = base.to_json();
    method["with"]["seeds"]["mode"] = mode;
    specs.push_back(descriptor_from_method(
        context, ConfigNode::parse(method.dump(), base.source() + ": " + base.path() + " (" + mode + ")")));
  }
  const std::int64_t shapes_per_dataset = config["shapes"].as_int();
  if (shapes_per_dataset < 0) config["shapes"].fail("must be >= 0 (0 = all shapes)");
  const std::int64_t permutation_seed = config["permutation_seed"].as_int();
  if (permutation_seed < 0) config["permutation_seed"].fail("must be >= 0");
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  const int cosine_decimals = static_cast<int>(config.get_int("cosine_decimals", 6));
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(protocol));
  context.record.set("descriptors", [&] {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t m = 0; m < modes.size(); ++m) j[modes[m]] = specs[m].to_json();
    return j;
  }());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"seed mode", {}, "l", false},
                   Column{"", {{"global cosine", Direction::higher}}, "c", true},
                   Column{"", {{"local rel. $L_2$", Direction::lower}}, "c", true}};
  for (const auto& column : columns) {
    const std::vector<std::size_t> indices =
        column.manifest ? spread_indices(column.manifest->shapes.size(), static_cast<int>(shapes_per_dataset))
                        : std::vector<std::size_t>{};
    for (std::size_t m = 0; m < modes.size(); ++m) {
      Row row;
      row.rank_group = column.name;
      row.cells = {Cell::text(column.name), Cell::text(modes[m])};
      if (!column.manifest) {
        row.cells.push_back(Cell::text("n/a"));
        row.cells.push_back(Cell::text("n/a"));
        table.rows.push_back(std::move(row));
        continue;
      }
      const Manifest& dataset = *column.manifest;
      const DescriptorSpec& spec = specs[m];
      // Original descriptors (cached path) and the global encoder. A fitted encoder (codebook, PCA)
      // is fitted once on the original dataset and applied unchanged to the permuted shape, so only
      // the locals differ; plain pooling needs no fit, hence only the checked shapes' descriptors.
      const bool fitted = protocol.kind == AggregationKind::vlad || protocol.pca_dimensions > 0;
      const LocalSet set = local_set(context.workspace, dataset, spec);
      FittedEncoder encoder;
      encoder.protocol = protocol;
      std::vector<std::string> encoder_keys;
      if (fitted) {
        encoder = run_retrieval(context.workspace, dataset, set, protocol).encoder;
        const RetrievalKeys keys = retrieval_keys(set.keys, dataset.label_indices(), protocol);
        encoder_keys = {keys.codebook, keys.projection};
      }
      // The reference locals are loaded only if some shape's check is not cached.
      std::once_flag locals_once;
      std::vector<Mat> locals(dataset.shapes.size());
      const auto load_locals = [&] {
        if (fitted) {
          locals = set.load();
        } else {
          parallel_for(indices.size(), [&](std::size_t j) {
            locals[indices[j]] =
                normalize_shape_descriptor(context.workspace.raw_local_descriptor(dataset, indices[j], spec),
                                           spec.normalization, dataset.name);
          });
        }
      };
      std::vector<ShapeCheck> checks(indices.size());
      {
        Progress progress("permuted DGM " + modes[m] + " " + dataset.name, indices.size(), "shapes");
        parallel_for(indices.size(), [&](std::size_t j) {
          const std::size_t index = indices[j];
          std::vector<std::string> upstream = {set.keys[index]};
          upstream.insert(upstream.end(), encoder_keys.begin(), encoder_keys.end());
          const std::string key = cache_key(
              stages::kPermutationCheck, 1,
              {{"permutation_seed", permutation_seed}, {"index", index}, {"aggregation", to_json(protocol)}},
              upstream);
          const Mat check = context.workspace.cache().matrix(stages::kPermutationCheck, key, [&] {
            std::call_once(locals_once, load_locals);
            const ShapeGeometry& original = context.workspace.geometry(dataset, index);
            // One stream per shape index: the permutation does not depend on which shapes are checked.
            Rng rng = Rng(static_cast<std::uint64_t>(permutation_seed)).split(index);
            const std::vector<int> perm = random_permutation(original.mesh.num_vertices(), rng);
            const ShapeGeometry permuted = make_geometry(renumber_vertices(original.mesh, perm));
            const Mat permuted_local = normalize_shape_descriptor(
                compute_local_descriptor(permuted, spec, nullptr), spec.normalization, dataset.name);
            Mat aligned(permuted_local.rows(), permuted_local.cols());
            for (std::size_t i = 0; i < perm.size(); ++i)
              aligned.row(perm[i]) = permuted_local.row(static_cast<Eigen::Index>(i));
            const Mat& reference = locals[index];
            const double reference_norm = reference.norm();
            Mat result(2, 1);
            result(1, 0) = reference_norm > 0 ? (aligned - reference).norm() / reference_norm
                                              : (aligned - reference).norm();
            // The global code of the permuted mesh as a pipeline would compute it (its own vertex
            // order; pooling and VLAD are sums over vertices, so alignment only changes rounding).
            const Mat codes = encoder.encode({reference, permuted_local});
            result(0, 0) = cosine(codes.row(0).transpose(), codes.row(1).transpose());
            return result;
          });
          checks[j].global_cosine = check(0, 0);
          checks[j].local_relative_l2 = check(1, 0);
          progress.tick();
        });
      }
      double mean_cosine = 0, mean_l2 = 0, min_cosine = 1, max_l2 = 0;
      nlohmann::json per_shape = nlohmann::json::array();
      for (std::size_t j = 0; j < indices.size(); ++j) {
        mean_cosine += checks[j].global_cosine / static_cast<double>(indices.size());
        mean_l2 += checks[j].local_relative_l2 / static_cast<double>(indices.size());
        min_cosine = std::min(min_cosine, checks[j].global_cosine);
        max_l2 = std::max(max_l2, checks[j].local_relative_l2);
        per_shape.push_back({{"index", indices[j]},
                             {"id", dataset.shapes[indices[j]].id},
                             {"global_cosine", checks[j].global_cosine},
                             {"local_rel_l2", checks[j].local_relative_l2}});
      }
      Cell cosine_cell = Cell::number(mean_cosine, cosine_decimals);
      Cell l2_cell = Cell::number(mean_l2);
      l2_cell.parts[0].scientific = true;
      row.cells.push_back(cosine_cell);
      row.cells.push_back(l2_cell);
      record_value(output, published, column, modes[m],
                   {{"global_cosine", mean_cosine},
                    {"local_rel_l2", mean_l2},
                    {"min_global_cosine", min_cosine},
                    {"max_local_rel_l2", max_l2},
                    {"shapes", indices.size()},
                    {"per_shape", per_shape}});
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
