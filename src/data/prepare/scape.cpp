// Recipe: SCAPE registered meshes (prepare.h, prepare_scape).
#include <cstdio>
#include <regex>

#include "core/errors.h"
#include "core/log.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_scape(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the SCAPE registered meshes mesh000 … mesh070 (.ply or .off)";
  require_directory(raw_dir, expected);
  static const std::regex pattern(R"(mesh(\d{1,9}))", std::regex::icase);
  std::vector<RawShape> raws;
  for (const fs::path& path : mesh_files_under(raw_dir, options.data_root / "scape")) {
    const std::string ext = lowercase_extension(path);
    std::smatch match;
    const std::string stem = path.stem().string();
    if ((ext != ".ply" && ext != ".off") || !std::regex_match(stem, match, pattern)) continue;
    char id[32];
    std::snprintf(id, sizeof id, "mesh%03d", std::stoi(match[1].str()));
    RawShape raw;
    raw.id = id;
    raw.label = "scape";  // one subject; the paper: one-label manifest, no class retrieval
    raw.source = path;
    raws.push_back(std::move(raw));
  }
  if (raws.empty())
    throw DatasetError(raw_dir.string() + ": no mesh###.ply / mesh###.off files found (expected " + expected +
                       ")");
  sort_by_stem(raws);
  require_unique_ids(raws);
  if (raws.size() != 71)
    log_warning(raw_dir.string() + ": found " + std::to_string(raws.size()) +
                " SCAPE meshes (the paper has 71)");
  const std::string reference_id = raws.front().id;
  for (RawShape& raw : raws) raw.reference_id = reference_id;

  Manifest manifest;
  manifest.name = "scape";
  manifest.paper_dataset = "scape";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "SCAPE registered meshes (Anguelov et al. 2005), one label 'scape' (not used for class retrieval); "
      "ground truth = identity through the shared template topology, indexing " +
      reference_id;
  manifest.label_kind = "subject";
  manifest.reference_id = reference_id;
  manifest.generator = generator_string("prepare_scape");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

}  // namespace pr
