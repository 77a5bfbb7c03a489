// Recipe: SHREC'20 track B high-resolution models (prepare.h, prepare_shrec20b).
#include <algorithm>
#include <regex>
#include <set>

#include "core/errors.h"
#include "core/log.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_shrec20b(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected =
      "the SHREC'20 track B high-resolution models from http://robertodyke.com/shrec2020/ "
      "(<class>[_<letter>].obj)";
  require_directory(raw_dir, expected);
  const std::vector<fs::path> all_files = mesh_files_under(raw_dir, options.data_root / "shrec20b");
  auto low_resolution = [&](const fs::path& path) {
    for (const auto& part : fs::relative(path, raw_dir).parent_path())
      if (lowercase(part.string()).find("lores") != std::string::npos) return true;
    return false;
  };
  std::vector<fs::path> files;
  for (const fs::path& path : all_files)
    if (!low_resolution(path)) files.push_back(path);
  if (files.empty())
    files = all_files;  // only the low-resolution release: use it (warned below)
  else if (files.size() < all_files.size())
    log_warning(raw_dir.string() + ": skipped " + std::to_string(all_files.size() - files.size()) +
                " meshes under 'lores' folders (the paper uses the high-resolution models)");
  if (files.empty())
    throw DatasetError(raw_dir.string() + ": no .obj/.ply/.off meshes found (expected " + expected + ")");
  if (files.size() == all_files.size() && std::any_of(files.begin(), files.end(), low_resolution))
    log_warning(raw_dir.string() +
                ": only low-resolution ('lores') models found; the paper uses the high-resolution ones");

  static const std::regex variant(R"((.+)_[a-z])");
  std::vector<RawShape> raws;
  for (const fs::path& path : files) {
    RawShape raw;
    raw.source = path;
    raw.id = path.stem().string();
    const std::string stem = lowercase(raw.id);
    std::smatch match;
    raw.label = std::regex_match(stem, match, variant) ? match[1].str() : stem;
    raws.push_back(std::move(raw));
  }
  std::sort(raws.begin(), raws.end(), [](const RawShape& a, const RawShape& b) { return a.id < b.id; });
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = "shrec20b";
  manifest.paper_dataset = "shrec20b";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "SHREC'20 track B non-isometric correspondence benchmark, high-resolution models (Dyke et al. 2020); "
      "labels = class (lower-case stem without a trailing _<letter> variant suffix); no dense ground truth";
  manifest.label_kind = "class";
  manifest.generator = generator_string("prepare_shrec20b");
  std::set<std::string> labels;
  for (const RawShape& raw : raws) labels.insert(raw.label);
  if (raws.size() != 14 || labels.size() != 11)
    log_warning(raw_dir.string() + ": " + std::to_string(raws.size()) + " SHREC'20 shapes with " +
                std::to_string(labels.size()) + " classes (the paper has 14 shapes, 11 classes)");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

}  // namespace pr
