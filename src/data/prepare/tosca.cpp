// Recipe: TOSCA high resolution, .mat or ASCII release (prepare.h, prepare_tosca).
#include <algorithm>
#include <cctype>
#include <map>

#include "core/errors.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_tosca(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the TOSCA high-resolution download: <name>.mat or <name>.vert + <name>.tri";
  require_directory(raw_dir, expected);
  std::map<std::string, RawShape> by_stem;
  for (const fs::path& path : files_under(raw_dir)) {
    const std::string ext = lowercase_extension(path);
    if (ext != ".mat" && ext != ".vert") continue;
    RawShape raw;
    raw.id = path.stem().string();
    raw.source = path;
    if (ext == ".mat") {
      raw.format = RawFormat::tosca_mat;
    } else {
      raw.format = RawFormat::tosca_ascii;
      raw.triangles = fs::path(path).replace_extension(".tri");
      if (!fs::exists(raw.triangles))
        throw DatasetError(path.string() + ": no matching " + raw.triangles.filename().string() +
                           " beside it");
    }
    const auto existing = by_stem.find(raw.id);
    if (existing != by_stem.end()) {
      // Both releases unpacked side by side: prefer the .mat (binary doubles, no text rounding).
      if (existing->second.format == RawFormat::tosca_mat || raw.format != RawFormat::tosca_mat) continue;
    }
    by_stem[raw.id] = std::move(raw);
  }
  if (by_stem.empty())
    throw DatasetError(raw_dir.string() + ": no TOSCA shapes found (expected " + expected + ")");

  // Order: by class, then by the numeric suffix (cat2 before cat10).
  std::vector<std::pair<std::pair<std::string, long>, RawShape>> ordered;
  for (auto& [stem, raw] : by_stem) {
    std::size_t digits = stem.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
    if (digits == 0)
      throw DatasetError(raw.source.string() + ": file name has no class prefix (expected e.g. cat0)");
    raw.label = stem.substr(0, digits);
    raw.reference_id = raw.label + "0";  // the class's null shape
    const long number = digits < stem.size() ? std::stol(stem.substr(digits)) : -1;
    ordered.push_back({{raw.label, number}, std::move(raw)});
  }
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RawShape> raws;
  for (auto& item : ordered) raws.push_back(std::move(item.second));

  Manifest manifest;
  manifest.name = "tosca";
  manifest.paper_dataset = "tosca";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "TOSCA high-resolution (Bronstein et al. 2008), labels = class (file stem without trailing "
      "digits); ground truth per class: gt/<id>.txt indexes the vertices of the class's null shape "
      "'<class>0' (shared vertex numbering), so reference_id is per class, not global";
  manifest.label_kind = "class";
  manifest.generator = generator_string("prepare_tosca");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

}  // namespace pr
