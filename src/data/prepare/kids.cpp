// Recipe: Kids, two subjects in 16 poses each (prepare.h, prepare_kids).
#include <algorithm>
#include <set>

#include "core/errors.h"
#include "core/log.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_kids(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the Kids download from https://cvg.cit.tum.de/data/datasets/kids: OFF meshes";
  require_directory(raw_dir, expected);
  const fs::path dataset_dir = options.data_root / "kids";
  const std::vector<fs::path> files = mesh_files_under(raw_dir, dataset_dir);
  if (files.empty())
    throw DatasetError(raw_dir.string() + ": no .off/.ply/.obj meshes found (expected " + expected + ")");
  std::set<fs::path> folders;
  std::set<std::string> prefixes;
  long long smallest_number = -1;
  for (const fs::path& path : files) {
    folders.insert(path.parent_path());
    const StemParts parts = split_trailing_number(path.stem().string());
    prefixes.insert(trim_separators(parts.prefix));
    if (parts.number >= 0 && (smallest_number < 0 || parts.number < smallest_number))
      smallest_number = parts.number;
  }
  // The label rule (prepare.h): folders, else stem prefixes, else the pose number's half.
  const bool by_folder = folders.size() > 1;
  const bool by_prefix = !by_folder && prefixes.size() > 1;
  const long long first_number = smallest_number == 1 ? 1 : 0;
  std::vector<RawShape> raws;
  for (const fs::path& path : files) {
    RawShape raw;
    raw.source = path;
    const StemParts parts = split_trailing_number(path.stem().string());
    if (by_folder) {
      std::string folder = fs::relative(path.parent_path(), raw_dir).generic_string();
      std::replace(folder.begin(), folder.end(), '/', '_');
      raw.label = folder == "." ? std::string("kids") : folder;
      std::string id = fs::relative(path, raw_dir).replace_extension().generic_string();
      std::replace(id.begin(), id.end(), '/', '_');
      raw.id = id;
    } else if (by_prefix) {
      raw.label = trim_separators(parts.prefix);
      raw.id = path.stem().string();
    } else {
      if (parts.number < 0)
        throw DatasetError(path.string() +
                           ": file stem has no trailing pose number (expected e.g. kid00 … kid31, "
                           "or the two subjects in separate folders)");
      raw.label = "subject_" + std::to_string((parts.number - first_number) / 16);
      raw.id = path.stem().string();
    }
    if (raw.label.empty()) throw DatasetError(path.string() + ": no subject name before the trailing number");
    raws.push_back(std::move(raw));
  }
  sort_by_stem(raws);
  std::stable_sort(raws.begin(), raws.end(),
                   [](const RawShape& a, const RawShape& b) { return a.label < b.label; });
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = "kids";
  manifest.paper_dataset = "kids";  // the paper's own dataset: verify compares its cells
  manifest.description =
      std::string("Kids (Rodola et al. 2014), labels = subject (") +
      (by_folder   ? "the mesh's folder"
       : by_prefix ? "file stem without its trailing number"
                   : "subject_<n / 16>, n = trailing number counted from " + std::to_string(first_number)) +
      "); no ground-truth correspondence";
  manifest.label_kind = "subject";
  manifest.generator = generator_string("prepare_kids");
  std::set<std::string> labels;
  for (const RawShape& raw : raws) labels.insert(raw.label);
  if (raws.size() != 32 || labels.size() != 2)
    log_warning(raw_dir.string() + ": " + std::to_string(raws.size()) + " Kids shapes with " +
                std::to_string(labels.size()) + " labels (the paper has 32 shapes, 2 labels)");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

}  // namespace pr
