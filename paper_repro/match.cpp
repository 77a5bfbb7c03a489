// paper_repro match: functional map + ZoomOut between two meshes, optionally scored against ground truth.
#include <fmt/core.h>

#include <charconv>
#include <iostream>
#include <optional>

#include "core/errors.h"
#include "core/fs.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "library_commands.h"
#include "mesh/geometry.h"
#include "repro/build_info.h"
#include "repro/registry.h"
#include "standalone.h"

namespace pr::cli {
namespace {

int parse_size(const std::string& text, const std::string& what) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 1)
    throw InvalidInputError(what + ": expected a positive integer, got '" + text + "'");
  return value;
}

// --zoomout "K0:K1" | "K1" | "none" into the request (K0 also sets --k when --k is not given).
void apply_zoomout(const std::string& text, experiments::MatchRequest& request) {
  if (text.empty()) return;
  const std::string what = "--zoomout " + text;
  if (text == "none" || text == "off") {
    request.no_zoomout = true;
    return;
  }
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    request.zoomout_final = parse_size(text, what);
    return;
  }
  const int start = parse_size(text.substr(0, colon), what);
  const int end = parse_size(text.substr(colon + 1), what);
  if (request.k && *request.k != start)
    throw InvalidInputError(
        fmt::format("{}: ZoomOut starts from the fitted {}x{} map (--k {}), so K0 must be {}", what,
                    *request.k, *request.k, *request.k, *request.k));
  request.k = start;
  request.zoomout_final = end;
}

nlohmann::json mesh_entry(const std::string& path, const PreparedMesh& mesh) {
  return {{"file", path},
          {"file_sha256", sha256_file(path)},
          {"processed_mesh_hash", mesh_hash(mesh.mesh)},
          {"vertices_in_file", mesh.raw_vertex_count},
          {"vertices_used", mesh.mesh.num_vertices()},
          {"validation_warnings", mesh.report.warnings}};
}

}  // namespace

int match_command(const GlobalOptions& global, const MatchOptions& options, bool out_given) {
  namespace fs = std::filesystem;
  const std::vector<LibraryLogEntry> log_before = library_log();
  experiments::MatchRequest request;
  request.descriptor = options.descriptor;
  request.overrides = experiments::overrides_from_assignments(options.assignments, "--set");
  request.k = options.k;
  request.samples = options.samples;
  apply_zoomout(options.zoomout, request);
  const experiments::MatchSettings settings = experiments::match_settings(default_experiments_dir(), request);

  const PreparedMesh source = prepare_mesh_file(options.source);
  const PreparedMesh target = prepare_mesh_file(options.target);
  std::optional<std::vector<int>> truth;
  std::vector<fs::path> truth_files(options.ground_truth.begin(), options.ground_truth.end());
  if (!truth_files.empty())
    truth = experiments::read_match_ground_truth(truth_files, options.source, source.raw_vertex_count,
                                                 options.target, target.raw_vertex_count);

  const fs::path out = out_given ? global.output_dir
                                 : global.output_dir / "matches" /
                                       (fs::path(options.target).stem().string() + "-to-" +
                                        fs::path(options.source).stem().string() + ".txt");
  const fs::path json =
      out.extension() == ".txt" ? fs::path(out).replace_extension(".json") : fs::path(out.string() + ".json");

  WorkspaceOptions workspace_options;
  workspace_options.data_root = global.data_root;
  workspace_options.cache_root = global.cache_dir;
  workspace_options.use_cache = !global.no_cache;
  Workspace workspace(workspace_options);
  const int iterations = settings.protocol.zoomout_iterations;
  log_info(fmt::format("[match] {} descriptors + {} eigenpairs on both shapes, functional map at k = {}{}",
                       options.descriptor, settings.protocol.spectrum.count, settings.k,
                       iterations > 0 ? fmt::format(", then ZoomOut {} -> {}", settings.k,
                                                    settings.k + iterations * settings.protocol.zoomout_step)
                                      : std::string(", no ZoomOut")));
  std::optional<Progress> zoomout_progress;
  const experiments::MatchResult result = experiments::match_prepared_meshes(
      source, target, settings, truth ? &*truth : nullptr, &workspace, [&](int /*done*/, int total) {
        // Progress counts its own ticks; only the total is needed, on the first call.
        if (!zoomout_progress)
          zoomout_progress.emplace("match: ZoomOut", static_cast<std::size_t>(total), "iterations");
        zoomout_progress->tick();
      });
  zoomout_progress.reset();

  write_vertex_ints(out, result.target_to_source);
  nlohmann::json record = {
      {"program", "paper_repro " + std::string(build_info::kVersion)},
      {"commit", build_info::kCommit},
      {"source", mesh_entry(options.source, source)},
      {"target", mesh_entry(options.target, target)},
      {"map",
       {{"file", out.string()},
        {"direction",
         "line t = the 0-based source vertex matched to target vertex t (input numbering; -1 where "
         "validation removed target vertex t); pyFM's p2p_21"},
        {"lines", result.target_to_source.size()}}},
      {"descriptor",
       {{"name", options.descriptor},
        {"overrides", request.overrides},
        {"settings", settings.descriptor.to_json()}}},
      {"protocol", experiments::to_json(settings.protocol)},
      {"fit",
       {{"iterations", result.fit.iterations},
        {"converged", result.fit.converged},
        {"initial_energy", result.fit.initial_energy},
        {"final_energy", result.fit.final_energy},
        {"message", result.fit.message}}},
      {"fit_zoomout_seconds", result.fit_zoomout_seconds}};
  std::cout << fmt::format(
      "match: {} (target -> source, {} lines); fit {} iterations, fit + ZoomOut {:.2f} s\n", out.string(),
      result.target_to_source.size(), result.fit.iterations, result.fit_zoomout_seconds);
  if (result.quality) {
    const experiments::MatchQuality& q = *result.quality;
    std::vector<std::string> files;
    for (const auto& f : truth_files) files.push_back(f.string());
    record["evaluation"] = {
        {"ground_truth", files},
        {"mean_geodesic_error", q.mean_geodesic_error},
        {"hit_at_10_percent", q.hit_rate},
        {"descriptor_nn_mean_geodesic_error", q.nn_mean_geodesic_error},
        {"descriptor_nn_hit_at_10_percent", q.nn_hit_rate},
        {"evaluated_target_vertices", q.evaluated},
        {"target_vertices_with_ground_truth", q.with_ground_truth},
        {"definition",
         "geodesic distance on the source (heat method) between the matched and the true source "
         "vertex, divided by sqrt(source area); hit: within 10% of the source's geodesic diameter"}};
    std::cout << fmt::format(
        "match: mean geodesic error {:.4f} (/ sqrt(area)), hit@10% {:.1f} % on {} target vertices "
        "(descriptor nearest neighbour: {:.4f}, {:.1f} %)\n",
        q.mean_geodesic_error, 100.0 * q.hit_rate, q.evaluated, q.nn_mean_geodesic_error,
        100.0 * q.nn_hit_rate);
  }
  record["library_log"] = library_log_since(log_before);
  write_file_atomic(json, record.dump(2) + "\n");
  std::cout << "match: record " << json.string() << "\n";
  return 0;
}

}  // namespace pr::cli
