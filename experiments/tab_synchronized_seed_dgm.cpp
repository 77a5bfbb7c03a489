// tab:synchronized-seed-dgm: ground-truth seed synchronisation as an upper bound for seed-
// conditioned descriptors in matching (paper "Descriptor–Solver Compatibility"): per seed frame,
// DGM with independently sampled target seeds vs the source's seeds copied to the target through
// the ground truth, scored by seed overlap, CSAS, descriptor NN and pyFM + ZoomOut.
#include <algorithm>
#include <limits>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "correspondence_common.h"
#include "descriptors/dgm.h"
#include "experiments.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {
namespace {

constexpr int kSynchronizedStageVersion = 1;

std::vector<int> seeds_of(Workspace& workspace, const Manifest& dataset, std::size_t index,
                          const DescriptorSpec& spec) {
  return workspace.dgm_details(dataset, index, spec).seeds;
}

// DGM of one shape with the given seeds, normalised like the spec; cached by mesh, spec and seeds.
Mat dgm_with_seeds(Workspace& workspace, const Manifest& dataset, std::size_t index,
                   const DescriptorSpec& spec, const std::vector<int>& seeds) {
  const ShapeGeometry& g = workspace.geometry(dataset, index);
  const std::string stage = stages::kDgmExplicitSeeds;
  const std::string key =
      cache_key(stage, kSynchronizedStageVersion + 100 * descriptor_stage_version(DescriptorFamily::dgm),
                {{"spec", spec.raw_key_json()}, {"seeds", seeds}}, {g.hash});
  const Mat raw = workspace.cache().matrix(stage, key, [&] {
    DgmOptions options = spec.dgm();
    options.explicit_seeds = seeds;
    if (options.scales_from_spectrum)
      return compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, options,
                         workspace.spectrum(dataset, index, spec.spectrum(), spec.mass)->values)
          .moments;
    return compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, options).moments;
  });
  return normalize_shape_descriptor(raw, spec.normalization,
                                    "synchronised DGM of " + dataset.shapes[index].id);
}

// The partial-ground-truth rule for seeds (common.h): a source seed without a ground-truth image
// on the target moves to the nearest source vertex (Euclidean, lowest index on ties) that has one;
// a seed that lands on another seed is dropped. Returns the seeds and how many moved.
std::pair<std::vector<int>, int> seeds_with_image(const TriMesh& source, const std::vector<int>& seeds,
                                                  const std::vector<int>& source_to_target) {
  std::vector<int> kept;
  int moved = 0;
  for (const int s : seeds) {
    int seed = s;
    if (source_to_target[static_cast<std::size_t>(s)] < 0) {
      ++moved;
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < source.num_vertices(); ++v)
        if (source_to_target[static_cast<std::size_t>(v)] >= 0) {
          const double d = (source.V.row(v) - source.V.row(s)).squaredNorm();
          if (d < best) best = d, seed = v;
        }
    }
    if (std::find(kept.begin(), kept.end(), seed) == kept.end()) kept.push_back(seed);
  }
  return {kept, moved};
}

}  // namespace

ExperimentOutput run_tab_synchronized_seed_dgm(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const std::vector<NamedMethod> frames = read_methods(context, config["seed_frames"]);
  for (const NamedMethod& frame : frames)
    if (frame.spec.family() != DescriptorFamily::dgm)
      config["seed_frames"].fail(frame.name + " is not a DGM descriptor");
  const std::vector<std::string> policies = config["policies"].as_strings();
  for (const std::string& policy : policies)
    if (policy != "independent" && policy != "synchronized")
      config["policies"].fail("unknown policy '" + policy + "' (independent, synchronized)");
  const int pair_count = static_cast<int>(config["pairs"].as_int());
  const FmapProtocol protocol = read_fmap_protocol(config["matching"], config["evaluation"]);
  const CsasOptions csas_options = read_csas_options(config["csas"]);
  ExperimentOutput output = open_table_run(context, columns);
  output.header_lines.push_back("matching protocol: " + to_json(protocol).dump());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column::label("seed frame"),
                   Column::label("policy"),
                   Column::metric("overlap", Direction::higher),
                   Column::metric("CSAS", Direction::higher),
                   Column::metric("NN err.", Direction::lower),
                   Column::metric("pyFM err.", Direction::lower),
                   Column::metric("pyFM hit@10%", Direction::higher)};
  for (const DatasetColumn& column : columns) {
    const std::string prefix = columns.size() > 1 ? column.display + " " : "";
    if (!column.manifest) {
      for (const NamedMethod& frame : frames)
        for (const std::string& policy : policies) {
          Row row;
          row.rank_group = column.role;
          row.cells = {Cell::text(prefix + frame.name), Cell::text(policy)};
          pad_with_not_available(row, table);
          table.rows.push_back(std::move(row));
        }
      continue;
    }
    const Manifest& dataset = *column.manifest;
    const std::vector<ShapePair> pairs = orient_pairs(ground_truth_pairs(dataset, pair_count), protocol);
    const std::vector<PairData> data = load_pairs(context.workspace, dataset, pairs, protocol);
    std::vector<double> evaluated, moved_share;  // per pair: target vertices with an image; seeds moved
    for (const PairData& pair : data) evaluated.push_back(mapped_fraction(pair.truth.target_to_source));
    for (const NamedMethod& frame : frames) {
      for (const std::string& policy : policies) {
        const bool synchronized = policy == "synchronized";
        std::vector<double> overlap(pairs.size()), alignment(pairs.size()), nn_error(pairs.size()),
            fm_error(pairs.size()), fm_hit(pairs.size());
        PyfmProgress progress("functional maps " + frame.name + " " + policy + " " + dataset.name,
                              pairs.size(), protocol);
        std::vector<double> moved(pairs.size(), 0.0);
        parallel_for(pairs.size(), [&](std::size_t i) {
          const PairData& pair = data[i];
          // Descriptor first: computing it caches the seeds that seeds_of reads.
          Mat source = matching_descriptor(context.workspace, dataset, pairs[i].source, frame.spec);
          std::vector<int> source_seeds = seeds_of(context.workspace, dataset, pairs[i].source, frame.spec);
          if (synchronized) {
            // Seeds restricted to vertices with an image; the source is recomputed on them if any moved.
            auto [kept, count] =
                seeds_with_image(pair.source->mesh, source_seeds, pair.truth.source_to_target);
            moved[i] = static_cast<double>(count) / static_cast<double>(source_seeds.size());
            if (count > 0) {
              source_seeds = std::move(kept);
              source = dgm_with_seeds(context.workspace, dataset, pairs[i].source, frame.spec, source_seeds);
            }
          }
          // The source's seeds carried to the target by the ground truth (those that have an image).
          std::vector<int> mapped;
          for (const int s : source_seeds)
            if (const int t = pair.truth.source_to_target[static_cast<std::size_t>(s)]; t >= 0)
              mapped.push_back(t);
          Mat target;
          std::vector<int> target_seeds;
          if (synchronized) {
            target_seeds = mapped;
            target = dgm_with_seeds(context.workspace, dataset, pairs[i].target, frame.spec, mapped);
          } else {
            target = matching_descriptor(context.workspace, dataset, pairs[i].target, frame.spec);
            target_seeds = seeds_of(context.workspace, dataset, pairs[i].target, frame.spec);
          }
          // Overlap: fraction of the target's seeds that are ground-truth images of source seeds.
          const std::set<int> mapped_set(mapped.begin(), mapped.end());
          int shared = 0;
          for (const int t : target_seeds) shared += mapped_set.count(t) > 0 ? 1 : 0;
          overlap[i] = static_cast<double>(shared) / static_cast<double>(target_seeds.size());
          alignment[i] =
              cached_csas(context.workspace, source, target, pair.truth.source_to_target, csas_options)
                  .csas_r2;
          nn_error[i] = evaluate_nn_map(pair, source, target).error;
          const MapQuality refined = evaluate_map(
              pair,
              run_pyfm(pair, source, target, protocol, protocol.fit.k_source, progress.on_zoomout_iteration())
                  .point_map);
          fm_error[i] = refined.error;
          fm_hit[i] = refined.hit;
          progress.fit_done();
        });
        if (synchronized) moved_share.insert(moved_share.end(), moved.begin(), moved.end());
        const MeanSpread a = mean_spread(overlap), b = mean_spread(alignment), c = mean_spread(nn_error),
                         d = mean_spread(fm_error), e = mean_spread(fm_hit);
        Row row;
        row.rank_group = column.role;
        row.cells = {Cell::text(prefix + frame.name),
                     Cell::text(policy),
                     Cell::number(a.mean),
                     Cell::number(b.mean),
                     Cell::number(c.mean),
                     Cell::number(d.mean),
                     Cell::number(e.mean)};
        table.rows.push_back(std::move(row));
        record_value(output, published, column, frame.name + " / " + policy,
                     {{"overlap", a.mean},
                      {"csas", b.mean},
                      {"nn_error", c.mean},
                      {"pyfm_error", d.mean},
                      {"pyfm_hit", e.mean},
                      {"spread",
                       {{"overlap", a.std},
                        {"csas", b.std},
                        {"nn_error", c.std},
                        {"pyfm_error", d.std},
                        {"pyfm_hit", e.std}}},
                      {"pairs", pairs.size()}});
      }
    }
    report_ground_truth(context, table, dataset, evaluated, moved_share);
    table.notes.push_back(fmt::format("{}: {} same-subject pairs; pyFM = fit at k = {} + ZoomOut to {}",
                                      column.name, pairs.size(), protocol.fit.k_source,
                                      required_eigenpairs(protocol, protocol.fit.k_source)));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
