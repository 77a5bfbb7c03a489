#include "standalone.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/parallel.h"
#include "data/manifest.h"
#include "data/raw_readers.h"
#include "repro/config.h"
#include "repro/protocols.h"

namespace pr::experiments {
namespace {

void merge_json(nlohmann::json& base, const nlohmann::json& overlay) {
  if (!base.is_object() || !overlay.is_object()) {
    base = overlay;
    return;
  }
  for (auto it = overlay.begin(); it != overlay.end(); ++it) merge_json(base[it.key()], it.value());
}

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

void add_override(nlohmann::json& overrides, const std::string& key, const nlohmann::json& value) {
  if (!overrides.is_object()) overrides = nlohmann::json::object();
  nlohmann::json* node = &overrides;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw InvalidInputError("descriptor setting '" + key + "': empty key component");
    if (dot == std::string::npos) {
      merge_json((*node)[part], value);
      return;
    }
    nlohmann::json& child = (*node)[part];
    if (!child.is_object()) child = nlohmann::json::object();
    node = &child;
    start = dot + 1;
  }
}

nlohmann::json overrides_from_assignments(const std::vector<std::string>& assignments,
                                          const std::string& where) {
  nlohmann::json overrides = nlohmann::json::object();
  for (const std::string& assignment : assignments) {
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0)
      throw InvalidInputError(where + " '" + assignment +
                              "': expected key=value, e.g. heat.system=as_written");
    const std::string key = assignment.substr(0, equals);
    const std::string text = assignment.substr(equals + 1);
    if (text.empty()) throw InvalidInputError(where + " '" + assignment + "': empty value");
    // The value is YAML, as in a config: 0.5, true, as_written, [0.01, 0.05].
    add_override(overrides, key, ConfigNode::parse(text, where + " " + key).to_json());
  }
  return overrides;
}

std::filesystem::path descriptor_library_file(const std::filesystem::path& experiments_dir) {
  return experiments_dir / "descriptors.yaml";
}

Mat processed_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec, Workspace* workspace,
                         const std::string& what) {
  // Reject a fitted normalisation before any work is done.
  if (spec.normalization != NormalizationScope::none && spec.normalization != NormalizationScope::per_shape)
    normalize_shape_descriptor(Mat(), spec.normalization, what);
  const Mat raw =
      workspace ? workspace->raw_local_descriptor(geometry, spec) : compute_local_descriptor(geometry, spec);
  return normalize_shape_descriptor(raw, spec.normalization, what);
}

Mat describe_prepared_mesh(const PreparedMesh& mesh, const DescriptorSpec& spec, Workspace* workspace,
                           const std::string& what) {
  const ShapeGeometry geometry = make_geometry(mesh.mesh);
  const Mat processed = processed_descriptor(geometry, spec, workspace, what);
  if (!mesh.removed_vertices()) return processed;
  Mat out = Mat::Constant(mesh.raw_vertex_count, processed.cols(), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index v = 0; v < processed.rows(); ++v)
    out.row(mesh.raw_index[static_cast<std::size_t>(v)]) = processed.row(v);
  return out;
}

MatchSettings match_settings(const std::filesystem::path& experiments_dir, const MatchRequest& request) {
  MatchSettings settings;
  settings.descriptor_name = request.descriptor;
  settings.descriptor = resolve_descriptor(descriptor_library_file(experiments_dir), request.descriptor,
                                           request.overrides, "--set");
  const ConfigNode config = ConfigNode::load_file(experiments_dir / "tab_pyfm_correspondence.yaml");
  FmapProtocol protocol = read_fmap_protocol(config["matching"], config["evaluation"]);
  const int k = request.k.value_or(protocol.fit.k_source);
  if (k < 2) throw InvalidInputError(fmt::format("--k {}: the functional map needs k ≥ 2", k));
  const int final_size =
      request.no_zoomout ? k : request.zoomout_final.value_or(std::max(k, kDefaultZoomoutFinal));
  if (final_size < k)
    throw InvalidInputError(
        fmt::format("--zoomout {}:{}: ZoomOut grows the fitted {}×{} map, so its final size must be ≥ k", k,
                    final_size, k, k));
  if ((final_size - k) % protocol.zoomout_step != 0)
    throw InvalidInputError(
        fmt::format("--zoomout {}:{}: the growth {} is not a multiple of the configured step {}", k,
                    final_size, final_size - k, protocol.zoomout_step));
  protocol.fit.k_source = protocol.fit.k_target = k;
  protocol.zoomout_iterations = (final_size - k) / protocol.zoomout_step;
  protocol.spectrum.count = std::max(protocol.spectrum.count, final_size);
  if (request.samples) {
    if (*request.samples < 0) throw InvalidInputError("--samples must be ≥ 0 (0 = every target vertex)");
    protocol.evaluation.max_samples = *request.samples;
  }
  settings.protocol = protocol;
  settings.k = k;
  return settings;
}

MatchResult match_prepared_meshes(const PreparedMesh& source, const PreparedMesh& target,
                                  const MatchSettings& settings, const std::vector<int>* ground_truth,
                                  Workspace* workspace,
                                  const std::function<void(int, int)>& on_zoomout_iteration) {
  const FmapProtocol& protocol = settings.protocol;
  if (ground_truth && static_cast<int>(ground_truth->size()) != target.raw_vertex_count)
    throw InvalidInputError(
        fmt::format("ground truth has {} entries, the target has {} vertices (one per target vertex)",
                    ground_truth->size(), target.raw_vertex_count));
  const ShapeGeometry geometries[2] = {make_geometry(source.mesh), make_geometry(target.mesh)};
  Mat descriptors[2];
  std::shared_ptr<const Spectrum> spectra[2];
  parallel_for(2, [&](std::size_t i) {
    const ShapeGeometry& g = geometries[i];
    descriptors[i] =
        processed_descriptor(g, settings.descriptor, workspace,
                             settings.descriptor_name + (i == 0 ? " of the source" : " of the target"));
    spectra[i] =
        workspace
            ? workspace->spectrum(g, protocol.spectrum, protocol.mass)
            : std::make_shared<const Spectrum>(compute_shape_spectrum(g, protocol.spectrum, protocol.mass));
  });
  PairData pair;
  pair.source = &geometries[0];
  pair.target = &geometries[1];
  pair.source_spectrum = spectra[0];
  pair.target_spectrum = spectra[1];
  MatchResult result;
  int with_ground_truth = 0;
  if (ground_truth) {
    std::vector<int> processed_source(static_cast<std::size_t>(source.raw_vertex_count), -1);
    for (std::size_t v = 0; v < source.raw_index.size(); ++v)
      processed_source[static_cast<std::size_t>(source.raw_index[v])] = static_cast<int>(v);
    pair.truth.target_to_source.assign(target.raw_index.size(), -1);
    pair.truth.source_to_target.assign(source.raw_index.size(), -1);
    for (std::size_t t = 0; t < target.raw_index.size(); ++t) {
      const int raw_source = (*ground_truth)[static_cast<std::size_t>(target.raw_index[t])];
      if (raw_source < -1 || raw_source >= source.raw_vertex_count)
        throw InvalidInputError(
            fmt::format("ground truth of target vertex {}: source vertex {} outside -1..{}",
                        target.raw_index[t], raw_source, source.raw_vertex_count - 1));
      const int s = raw_source < 0 ? -1 : processed_source[static_cast<std::size_t>(raw_source)];
      pair.truth.target_to_source[t] = s;
      if (s >= 0) {
        ++with_ground_truth;
        int& back = pair.truth.source_to_target[static_cast<std::size_t>(s)];
        if (back < 0) back = static_cast<int>(t);
      }
    }
    if (with_ground_truth == 0)
      throw DatasetError(
          "ground truth: no target vertex kept by validation has a source vertex kept by validation");
    // No key: this pair's evaluator is not shared with other pairs of the process.
    pair.evaluator = LazyEvaluator(
        "", [mesh = &pair.source->mesh, truth = pair.truth.target_to_source, options = protocol.evaluation] {
          return GeodesicErrorEvaluator(*mesh, truth, options);
        });
  }
  const PyfmResult fm =
      run_pyfm(pair, descriptors[0], descriptors[1], protocol, settings.k, on_zoomout_iteration);
  result.fit = fm.fit;
  result.fit_zoomout_seconds = fm.seconds;
  if (pair.evaluator) {
    const GeodesicErrorResult refined = pair.evaluator->evaluate(fm.point_map);
    const GeodesicErrorResult nn =
        pair.evaluator->evaluate(nn_descriptor_map(descriptors[0], descriptors[1]));
    MatchQuality quality;
    quality.mean_geodesic_error = refined.mean_error;
    quality.hit_rate = refined.hit_rate;
    quality.nn_mean_geodesic_error = nn.mean_error;
    quality.nn_hit_rate = nn.hit_rate;
    quality.evaluated = static_cast<int>(refined.evaluated_targets.size());
    quality.with_ground_truth = with_ground_truth;
    result.quality = quality;
  }
  result.target_to_source.assign(static_cast<std::size_t>(target.raw_vertex_count), -1);
  for (std::size_t t = 0; t < fm.point_map.size(); ++t)
    result.target_to_source[static_cast<std::size_t>(target.raw_index[t])] =
        source.raw_index[static_cast<std::size_t>(fm.point_map[t])];
  return result;
}

std::vector<int> read_match_ground_truth(const std::vector<std::filesystem::path>& files,
                                         const std::filesystem::path& source_mesh, int source_vertices,
                                         const std::filesystem::path& target_mesh, int target_vertices) {
  auto require_count = [&](const std::filesystem::path& file, std::size_t count) {
    if (static_cast<int>(count) != target_vertices)
      throw DatasetError(
          fmt::format("{}: {} entries, but the target {} has {} vertices (one line per target vertex)",
                      file.string(), count, target_mesh.filename().string(), target_vertices));
  };
  if (files.size() == 1) {
    const std::filesystem::path& file = files.front();
    std::vector<int> truth;
    if (lowercase_extension(file) == ".vts") {
      truth = read_vts(file, source_vertices, source_mesh);
      require_count(file, truth.size());
      return truth;
    }
    truth = read_vertex_ints(file, -1);
    require_count(file, truth.size());
    for (std::size_t t = 0; t < truth.size(); ++t)
      if (truth[t] < -1 || truth[t] >= source_vertices)
        throw DatasetError(fmt::format(
            "{}: entry {} (target vertex {}): source vertex {} outside -1..{} (0-based into {})",
            file.string(), t + 1, t, truth[t], source_vertices - 1, source_mesh.filename().string()));
    return truth;
  }
  if (files.size() == 2 && lowercase_extension(files[0]) == ".vts" &&
      lowercase_extension(files[1]) == ".vts") {
    const std::vector<int> source_of_template = read_vts(files[0], source_vertices, source_mesh);
    const std::vector<int> target_of_template = read_vts(files[1], target_vertices, target_mesh);
    if (source_of_template.size() != target_of_template.size())
      throw DatasetError(fmt::format(
          "{} has {} template vertices but {} has {} (the same template for both shapes)", files[0].string(),
          source_of_template.size(), files[1].string(), target_of_template.size()));
    std::vector<int> truth(static_cast<std::size_t>(target_vertices), -1);
    for (std::size_t t = source_of_template.size(); t-- > 0;)  // descending: the lowest template vertex wins
      truth[static_cast<std::size_t>(target_of_template[t])] = source_of_template[t];
    return truth;
  }
  throw InvalidInputError(
      "--gt takes one file (per target vertex the source vertex: .vts 1-based, else 0-based) or "
      "two .vts files (source's, then target's, template vertex → shape vertex)");
}

}  // namespace pr::experiments
