#include "correspondence_common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "matching/zoomout.h"

namespace pr::experiments {

PairTruth pair_ground_truth(const Manifest& dataset, const ShapePair& pair, int source_vertices, int target_vertices) {
  const ShapeEntry& source = dataset.shapes[pair.source];
  const ShapeEntry& target = dataset.shapes[pair.target];
  // Shape → reference vertex; the reference shape without a file maps to itself (has_ground_truth).
  const auto reference_of = [&](const ShapeEntry& shape, int vertices) {
    if (shape.correspondence_file.empty() && !dataset.reference_id.empty() &&
        shape.id == dataset.reference_id) {
      std::vector<int> identity(static_cast<std::size_t>(vertices));
      for (int v = 0; v < vertices; ++v) identity[static_cast<std::size_t>(v)] = v;
      return identity;
    }
    if (shape.correspondence_file.empty())
      throw DatasetError(dataset.name + ": shape " + shape.id + " has no correspondence file (gt/)");
    return read_vertex_ints(dataset.folder / shape.correspondence_file, vertices);
  };
  const std::vector<int> source_ref = reference_of(source, source_vertices);
  const std::vector<int> target_ref = reference_of(target, target_vertices);
  // Reference vertex → lowest vertex of each shape that maps to it.
  std::map<int, int> source_of_reference, target_of_reference;
  for (int s = 0; s < source_vertices; ++s)
    if (source_ref[static_cast<std::size_t>(s)] >= 0) source_of_reference.emplace(source_ref[static_cast<std::size_t>(s)], s);
  for (int t = 0; t < target_vertices; ++t)
    if (target_ref[static_cast<std::size_t>(t)] >= 0) target_of_reference.emplace(target_ref[static_cast<std::size_t>(t)], t);
  PairTruth truth;
  truth.target_to_source.assign(static_cast<std::size_t>(target_vertices), -1);
  truth.source_to_target.assign(static_cast<std::size_t>(source_vertices), -1);
  int matched = 0;
  for (int t = 0; t < target_vertices; ++t) {
    const auto it = source_of_reference.find(target_ref[static_cast<std::size_t>(t)]);
    if (target_ref[static_cast<std::size_t>(t)] >= 0 && it != source_of_reference.end()) {
      truth.target_to_source[static_cast<std::size_t>(t)] = it->second;
      ++matched;
    }
  }
  for (int s = 0; s < source_vertices; ++s) {
    const auto it = target_of_reference.find(source_ref[static_cast<std::size_t>(s)]);
    if (source_ref[static_cast<std::size_t>(s)] >= 0 && it != target_of_reference.end())
      truth.source_to_target[static_cast<std::size_t>(s)] = it->second;
  }
  if (matched == 0) throw DatasetError(dataset.name + ": shapes " + source.id + " and " + target.id + " share no reference vertex");
  return truth;
}

FmapProtocol read_fmap_protocol(const ConfigNode& matching, const ConfigNode& evaluation) {
  FmapProtocol protocol;
  const ConfigNode spectrum = matching["spectrum"];
  protocol.spectrum.count = static_cast<int>(spectrum["count"].as_int());
  protocol.spectrum.shift = spectrum["shift"].as_double();
  spectrum.reject_unknown();
  protocol.mass = matching["mass"].as_string() == "voronoi" ? MassType::voronoi : MassType::barycentric;
  if (matching["mass"].as_string() != "voronoi" && matching["mass"].as_string() != "barycentric")
    matching["mass"].fail("must be barycentric or voronoi");
  const ConfigNode fit = matching["fit"];
  const int k = static_cast<int>(fit["k"].as_int());
  if (k < 2) fit["k"].fail("must be ≥ 2");
  protocol.fit.k_source = protocol.fit.k_target = k;
  protocol.fit.w_descriptor = fit["w_descriptor"].as_double();
  protocol.fit.w_laplacian = fit["w_laplacian"].as_double();
  protocol.fit.w_dcomm = fit["w_dcomm"].as_double();
  protocol.fit.w_orient = fit["w_orient"].as_double();
  if (protocol.fit.w_orient != 0.0) fit["w_orient"].fail("the orientation term is not implemented; use 0 (the paper's pyFM runs set w_orient = 0)");
  protocol.fit.descriptor_subsample = static_cast<int>(fit["descriptor_subsample"].as_int());
  protocol.fit.normalize_descriptors = fit["normalize_descriptors"].as_bool();
  const std::string init = fit["init"].as_string();
  if (init != "zeros" && init != "identity") fit["init"].fail("must be zeros or identity");
  protocol.fit.init = init == "zeros" ? FunctionalMapInit::zeros : FunctionalMapInit::identity;
  fit.reject_unknown();
  const ConfigNode zoomout = matching["zoomout"];
  protocol.zoomout_iterations = static_cast<int>(zoomout["iterations"].as_int());
  protocol.zoomout_step = static_cast<int>(zoomout["step"].as_int());
  if (protocol.zoomout_iterations < 0) zoomout["iterations"].fail("must be ≥ 0");
  if (protocol.zoomout_step < 1) zoomout["step"].fail("must be ≥ 1");
  zoomout.reject_unknown();
  matching.reject_unknown();
  protocol.evaluation.max_samples = static_cast<int>(evaluation["samples"].as_int());
  if (protocol.evaluation.max_samples < 0) evaluation["samples"].fail("must be ≥ 0 (0 = every vertex)");
  protocol.evaluation.hit_fraction = evaluation["hit_fraction"].as_double();
  protocol.evaluation.seed = static_cast<std::uint64_t>(evaluation["seed"].as_int());
  evaluation.reject_unknown();
  if (required_eigenpairs(protocol, k) > protocol.spectrum.count)
    spectrum["count"].fail(fmt::format("needs at least k + iterations·step = {} eigenpairs", required_eigenpairs(protocol, k)));
  return protocol;
}

int required_eigenpairs(const FmapProtocol& protocol, int k_fit) {
  return k_fit + protocol.zoomout_iterations * protocol.zoomout_step;
}

nlohmann::json to_json(const FmapProtocol& p) {
  return {{"spectrum", {{"count", p.spectrum.count}, {"shift", p.spectrum.shift}}},
          {"mass", p.mass == MassType::voronoi ? "voronoi" : "barycentric"},
          {"fit",
           {{"k", p.fit.k_source},
            {"w_descriptor", p.fit.w_descriptor},
            {"w_laplacian", p.fit.w_laplacian},
            {"w_dcomm", p.fit.w_dcomm},
            {"w_orient", p.fit.w_orient},
            {"descriptor_subsample", p.fit.descriptor_subsample},
            {"normalize_descriptors", p.fit.normalize_descriptors},
            {"init", p.fit.init == FunctionalMapInit::zeros ? "zeros" : "identity"}}},
          {"zoomout", {{"iterations", p.zoomout_iterations}, {"step", p.zoomout_step}}},
          {"evaluation",
           {{"samples", p.evaluation.max_samples}, {"hit_fraction", p.evaluation.hit_fraction}, {"seed", p.evaluation.seed}}},
          {"direction", "p2p indexed by target vertex (pyFM p2p_21); errors on the source mesh / sqrt(source area)"}};
}

std::vector<PairData> load_pairs(Workspace& workspace, const Manifest& dataset, const std::vector<ShapePair>& pairs,
                                 const FmapProtocol& protocol) {
  // Spectra once per shape first (a shape can appear in several pairs).
  std::set<std::size_t> shape_set;
  for (const ShapePair& p : pairs) shape_set.insert({p.source, p.target});
  const std::vector<std::size_t> shapes(shape_set.begin(), shape_set.end());
  std::map<std::size_t, std::shared_ptr<const Spectrum>> spectra;
  std::vector<std::shared_ptr<const Spectrum>> computed(shapes.size());
  parallel_for(shapes.size(), [&](std::size_t i) {
    computed[i] = workspace.spectrum(dataset, shapes[i], protocol.spectrum, protocol.mass);
  });
  for (std::size_t i = 0; i < shapes.size(); ++i) spectra[shapes[i]] = computed[i];

  std::vector<PairData> loaded(pairs.size());
  parallel_for(pairs.size(), [&](std::size_t i) {
    PairData& data = loaded[i];
    data.pair = pairs[i];
    data.source = &workspace.geometry(dataset, pairs[i].source);
    data.target = &workspace.geometry(dataset, pairs[i].target);
    data.source_spectrum = spectra.at(pairs[i].source);
    data.target_spectrum = spectra.at(pairs[i].target);
    data.truth = pair_ground_truth(dataset, pairs[i], data.source->mesh.num_vertices(), data.target->mesh.num_vertices());
    data.evaluator = std::make_shared<const GeodesicErrorEvaluator>(data.source->mesh, data.truth.target_to_source,
                                                                    protocol.evaluation);
  });
  return loaded;
}

MapQuality evaluate_map(const PairData& pair, const std::vector<int>& target_to_source) {
  const GeodesicErrorResult result = pair.evaluator->evaluate(target_to_source);
  return {result.mean_error, result.hit_rate};
}

Mat matching_descriptor(Workspace& workspace, const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  return normalize_shape_descriptor(workspace.raw_local_descriptor(dataset, index, spec), spec.normalization,
                                    spec.family_name + " descriptor of " + dataset.shapes[index].id);
}

PyfmResult run_pyfm(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor,
                    const FmapProtocol& protocol, int k_fit) {
  const auto start = std::chrono::steady_clock::now();
  FunctionalMapOptions fit = protocol.fit;
  fit.k_source = fit.k_target = k_fit;
  PyfmResult result;
  const Mat C = fit_functional_map(*pair.source_spectrum, pair.source->mass(protocol.mass), source_descriptor,
                                   *pair.target_spectrum, pair.target->mass(protocol.mass), target_descriptor, fit,
                                   &result.fit);
  if (protocol.zoomout_iterations == 0) {
    result.point_map = point_map_from_fmap(C, *pair.source_spectrum, *pair.target_spectrum);
  } else {
    ZoomOutOptions refine;
    refine.k_final = required_eigenpairs(protocol, k_fit);
    refine.step = protocol.zoomout_step;
    result.point_map =
        zoomout(C, *pair.source_spectrum, *pair.target_spectrum, pair.target->mass(protocol.mass), refine).point_map;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pr::experiments
