#include "correspondence_common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "matching/zoomout.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {

namespace {
constexpr int kFunctionalMapStageVersion = 1;  // bump when src/matching changes a fit or ZoomOut
constexpr int kMapEvaluationStageVersion = 2;  // 2: √area and diameter stored beside the error
}  // namespace

namespace {

// The evaluators of the most recent pairs, shared by the matching tables of one process (they
// score different maps on the same pairs): its heat-method distances are built once per pair.
constexpr std::size_t kRecentEvaluators = 24;

std::shared_ptr<const GeodesicErrorEvaluator> shared_evaluator(
    const std::string& key, const std::function<GeodesicErrorEvaluator()>& make) {
  static std::mutex mutex;
  static std::vector<std::pair<std::string, std::shared_ptr<const GeodesicErrorEvaluator>>> recent;
  {
    std::lock_guard lock(mutex);
    for (const auto& [k, evaluator] : recent)
      if (k == key) return evaluator;
  }
  auto made = std::make_shared<const GeodesicErrorEvaluator>(make());
  std::lock_guard lock(mutex);
  recent.emplace_back(key, made);
  if (recent.size() > kRecentEvaluators) recent.erase(recent.begin());
  return made;
}

}  // namespace

struct LazyEvaluator::State {
  std::once_flag once;
  std::string key;
  std::function<GeodesicErrorEvaluator()> make;
  std::shared_ptr<const GeodesicErrorEvaluator> evaluator;
};

LazyEvaluator::LazyEvaluator(std::string key, std::function<GeodesicErrorEvaluator()> make)
    : state_(std::make_shared<State>()) {
  state_->key = std::move(key);
  state_->make = std::move(make);
}

const GeodesicErrorEvaluator& LazyEvaluator::get() const {
  if (!state_) throw std::logic_error("LazyEvaluator: no evaluator was set up");
  std::call_once(state_->once, [&] {
    state_->evaluator = state_->key.empty() ? std::make_shared<const GeodesicErrorEvaluator>(state_->make())
                                            : shared_evaluator(state_->key, state_->make);
  });
  return *state_->evaluator;
}

PairTruth pair_ground_truth(const Manifest& dataset, const ShapePair& pair, int source_vertices,
                            int target_vertices) {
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
    if (source_ref[static_cast<std::size_t>(s)] >= 0)
      source_of_reference.emplace(source_ref[static_cast<std::size_t>(s)], s);
  for (int t = 0; t < target_vertices; ++t)
    if (target_ref[static_cast<std::size_t>(t)] >= 0)
      target_of_reference.emplace(target_ref[static_cast<std::size_t>(t)], t);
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
  if (matched == 0)
    throw DatasetError(dataset.name + ": shapes " + source.id + " and " + target.id +
                       " share no reference vertex");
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
  if (protocol.fit.w_orient != 0.0)
    fit["w_orient"].fail(
        "the orientation term is not implemented; use 0 (the paper's pyFM runs set w_orient = 0)");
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
  const std::string direction = evaluation.get_choice(
      "map_direction", {"target_to_source", "source_to_target", "misread"}, "target_to_source");
  protocol.direction = direction == "source_to_target" ? MapDirection::source_to_target
                       : direction == "misread"        ? MapDirection::misread
                                                       : MapDirection::target_to_source;
  const std::string normalization =
      evaluation.get_choice("error_normalization", {"sqrt_area", "diameter", "none"}, "sqrt_area");
  protocol.normalization = normalization == "diameter" ? ErrorNormalization::diameter
                           : normalization == "none"   ? ErrorNormalization::none
                                                       : ErrorNormalization::sqrt_area;
  evaluation.reject_unknown();
  if (required_eigenpairs(protocol, k) > protocol.spectrum.count)
    spectrum["count"].fail(
        fmt::format("needs at least k + iterations·step = {} eigenpairs", required_eigenpairs(protocol, k)));
  return protocol;
}

int required_eigenpairs(const FmapProtocol& protocol, int k_fit) {
  return k_fit + protocol.zoomout_iterations * protocol.zoomout_step;
}

namespace {

nlohmann::json with_conventions(nlohmann::json j, const FmapProtocol& p) {
  // Only a non-default reading is written, so default records and table headers stay as they were.
  if (p.direction == MapDirection::source_to_target)
    j["direction"] = "roles swapped: p2p indexed by the pair's first shape; errors on its second shape";
  if (p.direction == MapDirection::misread)
    j["direction"] = "p2p_21 misread as p2p_12: errors d_target(map[v], gt(v)) on the target mesh";
  if (p.normalization == ErrorNormalization::diameter) j["evaluation"]["error_normalization"] = "diameter";
  if (p.normalization == ErrorNormalization::none) j["evaluation"]["error_normalization"] = "none";
  return j;
}

}  // namespace

nlohmann::json to_json(const FmapProtocol& p) {
  return with_conventions(
      {{"spectrum", {{"count", p.spectrum.count}, {"shift", p.spectrum.shift}}},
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
        {{"samples", p.evaluation.max_samples},
         {"hit_fraction", p.evaluation.hit_fraction},
         {"seed", p.evaluation.seed}}},
       {"direction",
        "p2p indexed by target vertex (pyFM p2p_21); errors on the source mesh / sqrt(source area)"}},
      p);
}

std::vector<ShapePair> orient_pairs(std::vector<ShapePair> pairs, const FmapProtocol& protocol) {
  if (protocol.direction == MapDirection::source_to_target)
    for (ShapePair& p : pairs) std::swap(p.source, p.target);
  return pairs;
}

std::vector<PairData> load_pairs(Workspace& workspace, const Manifest& dataset,
                                 const std::vector<ShapePair>& pairs, const FmapProtocol& protocol) {
  // Spectra once per shape first (a shape can appear in several pairs).
  std::set<std::size_t> shape_set;
  for (const ShapePair& p : pairs) shape_set.insert({p.source, p.target});
  const std::vector<std::size_t> shapes(shape_set.begin(), shape_set.end());
  std::map<std::size_t, std::shared_ptr<const Spectrum>> spectra;
  std::vector<std::shared_ptr<const Spectrum>> computed(shapes.size());
  {
    Progress progress(fmt::format("spectra {} eigenpairs {}", protocol.spectrum.count, dataset.name),
                      shapes.size(), "shapes");
    parallel_for(shapes.size(), [&](std::size_t i) {
      computed[i] = workspace.spectrum(dataset, shapes[i], protocol.spectrum, protocol.mass);
      progress.tick();
    });
  }
  for (std::size_t i = 0; i < shapes.size(); ++i) spectra[shapes[i]] = computed[i];

  std::vector<PairData> loaded(pairs.size());
  Progress progress("ground truth + geodesics " + dataset.name, pairs.size(), "pairs");
  parallel_for(pairs.size(), [&](std::size_t i) {
    PairData& data = loaded[i];
    data.pair = pairs[i];
    data.source = &workspace.geometry(dataset, pairs[i].source);
    data.target = &workspace.geometry(dataset, pairs[i].target);
    data.source_spectrum = spectra.at(pairs[i].source);
    data.target_spectrum = spectra.at(pairs[i].target);
    data.truth = pair_ground_truth(dataset, pairs[i], data.source->mesh.num_vertices(),
                                   data.target->mesh.num_vertices());
    data.normalization = protocol.normalization;
    data.cache = &workspace.cache();
    data.source_spectrum_key =
        workspace.spectrum_key(dataset, pairs[i].source, protocol.spectrum, protocol.mass);
    data.target_spectrum_key =
        workspace.spectrum_key(dataset, pairs[i].target, protocol.spectrum, protocol.mass);
    // map_direction misread: the target-indexed map is read as source-indexed, i.e. scored on the
    // target mesh against the source→target truth, which only lines up between meshes of equal size.
    const bool misread = protocol.direction == MapDirection::misread;
    if (misread && data.source->mesh.num_vertices() != data.target->mesh.num_vertices())
      throw InvalidInputError(
          fmt::format("map_direction misread: {} and {} have {} and {} vertices; a map can be "
                      "misread this way only between meshes of equal size",
                      dataset.shapes[pairs[i].source].id, dataset.shapes[pairs[i].target].id,
                      data.source->mesh.num_vertices(), data.target->mesh.num_vertices()));
    const ShapeGeometry* scored_on = misread ? data.target : data.source;
    std::vector<int> truth = misread ? data.truth.source_to_target : data.truth.target_to_source;
    const GeodesicErrorOptions& e = protocol.evaluation;
    data.evaluation_key = cache_key(stages::kMapEvaluation, kMapEvaluationStageVersion,
                                    {{"samples", e.max_samples},
                                     {"seed", e.seed},
                                     {"hit_fraction", e.hit_fraction},
                                     {"mode", to_string(e.mode)}},
                                    {scored_on->hash, ints_content_hash(truth)});
    data.evaluator = LazyEvaluator(data.evaluation_key, [mesh = &scored_on->mesh, truth = std::move(truth),
                                                         options = protocol.evaluation] {
      return GeodesicErrorEvaluator(*mesh, truth, options);
    });
    progress.tick();
  });
  return loaded;
}

std::string map_evaluation_key(const PairData& pair, const std::vector<int>& target_to_source) {
  return cache_key(stages::kMapEvaluation, kMapEvaluationStageVersion, {},
                   {pair.evaluation_key, ints_content_hash(target_to_source)});
}

MapQuality evaluate_map(const PairData& pair, const std::vector<int>& target_to_source) {
  // The cached quality is the mean error in units of √area; the other normalisations are rescaled
  // from it with the evaluation mesh's √area and diameter, stored alongside.
  const auto evaluate = [&] {
    const GeodesicErrorResult result = pair.evaluator->evaluate(target_to_source);
    Mat packed(4, 1);
    packed << result.mean_error, result.hit_rate, result.sqrt_area, result.diameter;
    return packed;
  };
  const Mat quality = pair.cache ? pair.cache->matrix(stages::kMapEvaluation,
                                                      map_evaluation_key(pair, target_to_source), evaluate)
                                 : evaluate();
  double error = quality(0, 0);
  if (pair.normalization == ErrorNormalization::none) error *= quality(2, 0);
  if (pair.normalization == ErrorNormalization::diameter) error *= quality(2, 0) / quality(3, 0);
  return {error, quality(1, 0)};
}

Mat matching_descriptor(Workspace& workspace, const Manifest& dataset, std::size_t index,
                        const DescriptorSpec& spec) {
  return normalize_shape_descriptor(workspace.raw_local_descriptor(dataset, index, spec), spec.normalization,
                                    spec.family_name() + " descriptor of " + dataset.shapes[index].id);
}

MapQuality evaluate_nn_map(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor) {
  if (!pair.cache) return evaluate_map(pair, nn_descriptor_map(source_descriptor, target_descriptor));
  const std::string key = cache_key(
      stages::kNnMapEvaluation, kMapEvaluationStageVersion,
      {{"error_normalization", pair.normalization == ErrorNormalization::sqrt_area  ? "sqrt_area"
                               : pair.normalization == ErrorNormalization::diameter ? "diameter"
                                                                                    : "none"}},
      {pair.evaluation_key, matrix_content_hash(source_descriptor), matrix_content_hash(target_descriptor)});
  const Mat quality = pair.cache->matrix(stages::kNnMapEvaluation, key, [&] {
    const MapQuality q = evaluate_map(pair, nn_descriptor_map(source_descriptor, target_descriptor));
    Mat packed(2, 1);
    packed << q.error, q.hit;
    return packed;
  });
  return {quality(0, 0), quality(1, 0)};
}

std::string functional_map_key(const PairData& pair, const Mat& source_descriptor,
                               const Mat& target_descriptor, const FmapProtocol& protocol, int k_fit) {
  nlohmann::json config = to_json(protocol);
  config.erase("evaluation");  // scoring the map is a separate stage
  config["fit"]["k"] = k_fit;
  const FunctionalMapOptions& fit = protocol.fit;
  config["solver"] = {{"max_iterations", fit.max_iterations},
                      {"function_tolerance", fit.function_tolerance},
                      {"gradient_tolerance", fit.gradient_tolerance},
                      {"lbfgs_rank", fit.lbfgs_rank}};
  return cache_key(stages::kFunctionalMap, kFunctionalMapStageVersion, config,
                   {pair.source_spectrum_key, pair.target_spectrum_key,
                    matrix_content_hash(source_descriptor), matrix_content_hash(target_descriptor)});
}

namespace {

PyfmResult compute_pyfm(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor,
                        const FmapProtocol& protocol, int k_fit,
                        const std::function<void(int, int)>& on_zoomout_iteration) {
  const auto start = std::chrono::steady_clock::now();
  FunctionalMapOptions fit = protocol.fit;
  fit.k_source = fit.k_target = k_fit;
  PyfmResult result;
  const Mat C = fit_functional_map(*pair.source_spectrum, pair.source->mass(protocol.mass), source_descriptor,
                                   *pair.target_spectrum, pair.target->mass(protocol.mass), target_descriptor,
                                   fit, &result.fit);
  if (protocol.zoomout_iterations == 0) {
    result.point_map = point_map_from_fmap(C, *pair.source_spectrum, *pair.target_spectrum);
  } else {
    ZoomOutOptions refine;
    refine.k_final = required_eigenpairs(protocol, k_fit);
    refine.step = protocol.zoomout_step;
    refine.on_iteration = on_zoomout_iteration;
    result.point_map =
        zoomout(C, *pair.source_spectrum, *pair.target_spectrum, pair.target->mass(protocol.mass), refine)
            .point_map;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

PyfmResult run_pyfm(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor,
                    const FmapProtocol& protocol, int k_fit,
                    const std::function<void(int, int)>& on_zoomout_iteration) {
  if (!pair.cache)
    return compute_pyfm(pair, source_descriptor, target_descriptor, protocol, k_fit, on_zoomout_iteration);
  const std::string key = functional_map_key(pair, source_descriptor, target_descriptor, protocol, k_fit);
  const std::string blob = pair.cache->blob(stages::kFunctionalMap, key, [&] {
    const PyfmResult fm =
        compute_pyfm(pair, source_descriptor, target_descriptor, protocol, k_fit, on_zoomout_iteration);
    Mat numbers(3, 1);
    numbers << fm.fit.initial_energy, fm.fit.final_energy, fm.seconds;
    return PayloadWriter()
        .add(fm.point_map)
        .add(numbers)
        .add(nlohmann::json{
            {"iterations", fm.fit.iterations}, {"converged", fm.fit.converged}, {"message", fm.fit.message}})
        .bytes();
  });
  PayloadReader in(blob);
  PyfmResult result;
  result.point_map = in.ints();
  const Mat numbers = in.matrix();
  const nlohmann::json summary = in.json();
  result.fit.initial_energy = numbers(0, 0);
  result.fit.final_energy = numbers(1, 0);
  result.seconds = numbers(2, 0);
  result.fit.iterations = summary.at("iterations").get<int>();
  result.fit.converged = summary.at("converged").get<bool>();
  result.fit.message = summary.at("message").get<std::string>();
  return result;
}

}  // namespace pr::experiments
