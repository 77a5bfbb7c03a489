// Recipe: MPI-FAUST registrations (prepare.h, prepare_faust_reg).
#include <algorithm>
#include <cstdio>
#include <regex>

#include "core/errors.h"
#include "core/log.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_faust_reg(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the MPI-FAUST download";
  require_directory(raw_dir, expected);
  // Accept the MPI-FAUST root, its parent (the unpacked zip) or the registrations folder itself.
  const std::regex pattern(R"(tr_reg_(\d+)\.ply)", std::regex::icase);
  std::vector<std::pair<int, fs::path>> found;
  for (const fs::path& candidate : {raw_dir / "training" / "registrations",
                                    raw_dir / "MPI-FAUST" / "training" / "registrations", raw_dir}) {
    if (!fs::is_directory(candidate)) continue;
    for (const auto& item : fs::directory_iterator(candidate)) {
      std::smatch match;
      const std::string filename = item.path().filename().string();
      if (item.is_regular_file() && std::regex_match(filename, match, pattern))
        found.emplace_back(std::stoi(match[1].str()), item.path());
    }
    if (!found.empty()) break;
  }
  if (found.empty())
    throw DatasetError(raw_dir.string() + ": no training/registrations/tr_reg_*.ply files found (expected " +
                       expected + ")");
  std::sort(found.begin(), found.end());
  for (std::size_t i = 1; i < found.size(); ++i)
    if (found[i].first == found[i - 1].first)
      throw DatasetError(found[i].second.string() + ": duplicates " + found[i - 1].second.string());
  if (found.size() != 100)
    log_warning(raw_dir.string() + ": found " + std::to_string(found.size()) +
                " FAUST registrations (the paper uses all 100)");

  std::vector<RawShape> raws;
  char id[32];
  std::snprintf(id, sizeof id, "tr_reg_%03d", found.front().first);
  const std::string reference_id = id;
  for (const auto& [index, path] : found) {
    RawShape raw;
    std::snprintf(id, sizeof id, "tr_reg_%03d", index);
    raw.id = id;
    raw.label = "subject_" + std::to_string(index / 10);  // FAUST: 10 subjects × 10 poses, in order
    raw.source = path;
    raw.reference_id = reference_id;
    raws.push_back(std::move(raw));
  }

  Manifest manifest;
  manifest.name = "faust_reg";
  manifest.paper_dataset = "faust_reg";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "MPI-FAUST registered training meshes (Bogo et al. 2014), labels = subject (index / 10); "
      "ground truth = identity through the shared registration template, indexing " +
      reference_id;
  manifest.label_kind = "subject";
  manifest.reference_id = reference_id;
  manifest.generator = generator_string("prepare_faust_reg");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

}  // namespace pr
