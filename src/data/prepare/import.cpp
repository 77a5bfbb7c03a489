// Recipe: any folder of meshes, labels from a regex on the file stem (prepare.h, import_dataset).
#include <algorithm>
#include <map>
#include <regex>

#include "core/errors.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path import_dataset(const std::string& name, const fs::path& dir, const std::string& label_regex,
                        const PrepareOptions& options) {
  static const std::regex valid_name(R"([A-Za-z0-9][A-Za-z0-9_.-]*)");
  if (!std::regex_match(name, valid_name) || name == "raw")
    throw InvalidInputError("dataset name '" + name +
                            "': expected letters, digits, '_', '-' or '.' (not 'raw')");
  std::regex label_pattern;
  try {
    label_pattern = std::regex(label_regex);
  } catch (const std::regex_error& e) {
    throw InvalidInputError("label regex '" + label_regex + "': " + e.what());
  }
  require_directory(dir, "a folder of .off/.ply/.obj meshes");
  const fs::path dataset_dir = options.data_root / name;

  std::vector<RawShape> raws;
  std::map<std::string, fs::path> seen_ids;
  // mesh_files_under skips the output folder: our own output inside the input is never re-imported.
  for (const fs::path& path : mesh_files_under(dir, dataset_dir)) {
    const std::string stem = path.stem().string();
    std::smatch match;
    if (!std::regex_search(stem, match, label_pattern))
      throw DatasetError(path.string() + ": file stem '" + stem + "' does not match label regex '" +
                         label_regex + "'");
    const std::string label = match.size() > 1 ? match[1].str() : match[0].str();
    if (label.empty())
      throw DatasetError(path.string() + ": label regex '" + label_regex + "' gives an empty label for '" +
                         stem + "'");
    RawShape raw;
    std::string id = fs::relative(path, dir).replace_extension().generic_string();
    std::replace(id.begin(), id.end(), '/', '_');
    const auto [previous, inserted] = seen_ids.emplace(id, path);
    if (!inserted)
      throw DatasetError(path.string() + ": shape id '" + id + "' also used by " + previous->second.string());
    raw.id = id;
    raw.label = label;
    raw.source = path;
    raws.push_back(std::move(raw));
  }
  if (raws.empty()) throw DatasetError(dir.string() + ": no .off/.ply/.obj files found");

  Manifest manifest;
  manifest.name = name;
  manifest.description = "imported from " + dir.string() + ", labels from regex '" + label_regex +
                         "' on the file stem; no ground-truth correspondence";
  manifest.label_kind = "class";
  manifest.generator = generator_string("import_dataset --label-regex '" + label_regex + "'");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

}  // namespace pr
