// paper_repro describe: per-vertex descriptors of any OFF/PLY/OBJ mesh as .npy + a JSON sidecar.
#include <fmt/core.h>

#include <chrono>
#include <iostream>
#include <map>

#include "core/errors.h"
#include "core/fs.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "library_commands.h"
#include "lift/npy.h"
#include "mesh/geometry.h"
#include "repro/build_info.h"
#include "repro/protocols.h"
#include "repro/registry.h"
#include "repro/stages.h"
#include "standalone.h"

namespace pr::cli {

void add_library_commands(CLI::App& app, LibraryCommands& commands) {
  commands.out = app.get_option("--out");
  DescribeOptions& d = commands.describe_options;
  commands.describe = app.add_subcommand(
      "describe",
      "per-vertex descriptors of OFF/PLY/OBJ meshes: <out>/<stem>.<descriptor>.npy (float32, #V x d, rows "
      "in the file's vertex order; a vertex that validation removes -- unreferenced, or outside the largest "
      "component -- gets a row of NaN) and a .json sidecar (resolved settings, mesh hashes, removed "
      "vertices); --out DIR (default: results/descriptors). Meshes are validated, centred and scaled to "
      "unit area as by `data import`");
  commands.describe->add_option("meshes", d.meshes, "mesh files (.off, .ply, .obj)")->required();
  commands.describe->add_option(
      "--descriptor", d.descriptor,
      "an entry of experiments/descriptors.yaml: dgm, hks, wks, sihks, gmsd_hks, gmsd_wks, "
      "hks_cheb, hks_pade, hks_mr, normal_lift (default dgm)");
  commands.describe
      ->add_option("--set", d.assignments,
                   "key=value over the descriptor's YAML entry, repeatable, dotted keys, YAML values "
                   "(e.g. --set heat.system=as_written --set seeds.count=32)")
      ->allow_extra_args(false);  // one assignment per --set: the meshes that follow stay positional
  commands.describe->add_flag("--float64", d.float64, "write float64 (<f8) instead of float32");

  MatchOptions& m = commands.match_options;
  commands.match = app.add_subcommand(
      "match",
      "point map between two meshes: functional map (pyFM's energy, tab_pyfm_correspondence.yaml's "
      "weights) + ZoomOut. The map goes TARGET -> SOURCE: line t of --out (default "
      "results/matches/<target>-to-<source>.txt) is the 0-based source vertex matched to target vertex t "
      "(input numbering; -1 where validation removed t). With --gt: mean geodesic error (/ sqrt(source "
      "area)) and hit@10% printed and in the .json sidecar");
  commands.match->add_option("source", m.source, "source mesh (pyFM's mesh1)")->required();
  commands.match->add_option("target", m.target, "target mesh (pyFM's mesh2)")->required();
  commands.match->add_option("--descriptor", m.descriptor, "descriptor entry (default wks)");
  commands.match
      ->add_option("--set", m.assignments, "key=value over the descriptor's YAML entry (as for describe)")
      ->allow_extra_args(false);
  commands.match->add_option("--k", m.k, "functional-map basis size (default 35)");
  commands.match->add_option(
      "--zoomout", m.zoomout,
      "K0:K1 (K0 = --k) or K1: ZoomOut from the fitted map to K1 modes (default 35:80); none: "
      "no ZoomOut");
  commands.match
      ->add_option("--gt", m.ground_truth,
                   "ground truth: a file with one line per target vertex holding its source vertex (.vts: "
                   "1-based; else 0-based, -1 = none), or the two shapes' template .vts files (source's "
                   "first)")
      ->expected(1, 2);
  commands.match->add_option("--samples", m.samples,
                             "target vertices evaluated with --gt (default 500; 0 = all)");
}

std::optional<int> run_library_commands(const LibraryCommands& commands, const GlobalOptions& global) {
  const bool out_given = commands.out && commands.out->count() > 0;
  if (commands.describe->parsed()) return describe_command(global, commands.describe_options, out_given);
  if (commands.match->parsed()) return match_command(global, commands.match_options, out_given);
  return std::nullopt;
}

namespace {

nlohmann::json provenance() {
  return {{"program", "paper_repro " + std::string(build_info::kVersion)}, {"commit", build_info::kCommit}};
}

}  // namespace

int describe_command(const GlobalOptions& global, const DescribeOptions& options, bool out_given) {
  namespace fs = std::filesystem;
  const std::vector<LibraryLogEntry> log_before = library_log();
  const fs::path experiments = default_experiments_dir();
  const fs::path library = experiments::descriptor_library_file(experiments);
  const nlohmann::json overrides = experiments::overrides_from_assignments(options.assignments, "--set");
  const DescriptorSpec spec = resolve_descriptor(library, options.descriptor, overrides, "--set");
  // Outputs are named by stem: two inputs with one stem would overwrite each other.
  std::map<std::string, fs::path> stems;
  for (const auto& mesh : options.meshes) {
    const auto [it, inserted] = stems.emplace(fs::path(mesh).stem().string(), mesh);
    if (!inserted)
      throw InvalidInputError(
          mesh + ": same file stem as " + it->second.string() +
          " (outputs are <stem>.<descriptor>.npy); describe them into separate --out folders");
  }
  // Every mesh is read and validated before any descriptor is computed: a bad one stops the run
  // with nothing written.
  std::vector<PreparedMesh> meshes;
  for (const auto& mesh : options.meshes) meshes.push_back(prepare_mesh_file(mesh));

  const fs::path out_dir = out_given ? global.output_dir : global.output_dir / "descriptors";
  WorkspaceOptions workspace_options;
  workspace_options.data_root = global.data_root;
  workspace_options.cache_root = global.cache_dir;
  workspace_options.use_cache = !global.no_cache;
  Workspace workspace(workspace_options);
  const std::string stage = descriptor_stage(spec.family());
  Progress progress("describe " + options.descriptor, meshes.size(), "meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const PreparedMesh& mesh = meshes[i];
    const fs::path input = options.meshes[i];
    // A line before the work: one large mesh is a single step of the progress count.
    log_info(fmt::format("[describe {}] {}: {} vertices, {} faces", options.descriptor, input.string(),
                         mesh.mesh.num_vertices(), mesh.mesh.num_faces()));
    const auto start = std::chrono::steady_clock::now();
    const auto before = workspace.cache().stats();
    const Mat values = experiments::describe_prepared_mesh(mesh, spec, &workspace, input.string());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto after = workspace.cache().stats();
    const auto count = [&](const std::map<std::string, CacheStageStats>& stats, bool hits) {
      const auto it = stats.find(stage);
      return it == stats.end() ? 0 : hits ? it->second.hits : it->second.computed;
    };
    const std::string cache_state = !workspace.cache().enabled()               ? "disabled (--no-cache)"
                                    : count(after, true) > count(before, true) ? "hit"
                                                                               : "computed and stored";

    const std::string base = input.stem().string() + "." + options.descriptor;
    const fs::path npy = out_dir / (base + ".npy");
    const fs::path json = out_dir / (base + ".json");
    std::vector<int> removed;
    {
      std::vector<char> kept(static_cast<std::size_t>(mesh.raw_vertex_count), 0);
      for (int v : mesh.raw_index) kept[static_cast<std::size_t>(v)] = 1;
      for (int v = 0; v < mesh.raw_vertex_count; ++v)
        if (!kept[static_cast<std::size_t>(v)]) removed.push_back(v);
    }
    const ShapeGeometry geometry = make_geometry(mesh.mesh);
    nlohmann::json sidecar = provenance();
    sidecar["mesh"] = {{"file", input.string()},
                       {"file_sha256", sha256_file(input)},
                       {"processed_mesh_hash", geometry.hash},
                       {"vertices_in_file", mesh.raw_vertex_count},
                       {"vertices_used", mesh.mesh.num_vertices()},
                       {"faces_used", mesh.mesh.num_faces()},
                       {"removed_vertices", removed},
                       {"validation_warnings", mesh.report.warnings},
                       {"preprocessing", "validated (largest component kept), centred, scaled to unit area"}};
    sidecar["descriptor"] = {{"name", options.descriptor},
                             {"library", library.string()},
                             {"library_sha256", sha256_file(library)},
                             {"overrides", overrides},
                             {"settings", spec.to_json()}};
    sidecar["output"] = {{"file", npy.filename().string()},
                         {"dtype", options.float64 ? "<f8" : "<f4"},
                         {"shape", {values.rows(), values.cols()}},
                         {"rows", "vertices of the input file in its order; NaN rows for removed_vertices"}};
    sidecar["cache"] = {
        {"stage", stage}, {"key", workspace.descriptor_key(geometry, spec)}, {"state", cache_state}};
    sidecar["seconds"] = seconds;
    sidecar["library_log"] = library_log_since(log_before);
    write_npy_matrix(npy, values, !options.float64);
    write_file_atomic(json, sidecar.dump(2) + "\n");
    std::cout << fmt::format("describe: {} -> {} ({} x {}{}, {:.2f} s, cache {})\n", input.string(),
                             npy.string(), values.rows(), values.cols(),
                             removed.empty() ? "" : fmt::format(", {} NaN rows", removed.size()), seconds,
                             cache_state);
    progress.tick();
  }
  return 0;
}

}  // namespace pr::cli
