#include "repro/dataset_store.h"

#include <chrono>
#include <set>
#include <vector>

#include "core/errors.h"
#include "core/log.h"
#include "repro/record.h"

namespace pr {

DatasetStore::DatasetStore(DatasetStoreOptions options, RunRecord* const& record)
    : options_(std::move(options)), record_(record) {}

bool DatasetStore::is_synthetic_name(const std::string& name) {
  for (const auto& view : kSyntheticViews)
    if (view == name) return true;
  return false;
}

std::string DatasetStore::unavailable_reason(const std::string& name) const {
  if (is_synthetic_name(name)) return "";
  if (name.rfind("synth_", 0) == 0)
    return "unknown synthetic view '" + name + "' (built-in views: synth_faust_reg, synth_tosca)";
  const auto manifest = options_.data_root / name / "manifest.yaml";
  if (std::filesystem::exists(manifest)) return "";
  std::string hint = name;
  for (char& c : hint)
    if (c == '_') c = '-';
  static const std::set<std::string> preparable = {"faust_reg", "tosca",   "kids",    "shrec20b",
                                                   "scape",     "faust_r", "scape_r", "tosca_r"};
  const std::string how =
      preparable.count(name)
          ? "run `paper_repro data prepare " + hint + " --raw <download dir>`"
          : "run `paper_repro data import " + name + " --dir <meshes> --label-regex <regex>`";
  return "dataset '" + name + "' is not prepared under " + options_.data_root.string() + " (" + how +
         ", or see `paper_repro data status`)";
}

const Manifest& DatasetStore::dataset(const std::string& name) {
  {
    std::lock_guard lock(mutex_);
    auto it = datasets_.find(name);
    if (it != datasets_.end()) return *it->second;
  }
  const std::string reason = unavailable_reason(name);
  if (!reason.empty()) throw DatasetError(reason);
  {
    std::lock_guard lock(mutex_);
    if (auto refused = refused_datasets_.find(name); refused != refused_datasets_.end())
      throw DatasetError(refused->second);  // its problems were reported when it was first opened
  }
  std::filesystem::path manifest_path;
  if (is_synthetic_name(name)) {
    const auto start = std::chrono::steady_clock::now();
    SyntheticSummary summary;
    manifest_path =
        ensure_synthetic_view(options_.cache_root / "synthetic" / synthetic_options_tag(options_.synthetic),
                              name, options_.synthetic, &summary);
    if (record_)
      record_->add_stage_time(
          "synthetic:" + name,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::lock_guard lock(mutex_);
    synthetic_summaries_[name] = summary;
  } else {
    manifest_path = options_.data_root / name / "manifest.yaml";
  }
  auto manifest = std::make_unique<Manifest>(read_manifest(manifest_path));
  if (!is_synthetic_name(name)) {
    // Nothing is computed on a dataset until every listed file is usable (or --skip-bad drops them).
    const std::vector<ManifestProblem> problems = check_manifest_files(*manifest);
    for (const ManifestProblem& problem : problems) {
      if (options_.skip_bad)
        log_warning("--skip-bad: leaving out " + problem.message);
      else
        log_error(problem.message);
    }
    if (!problems.empty() && !options_.skip_bad) {
      const std::string refusal =
          manifest_path.string() + ": " + std::to_string(problems.size()) + " of " +
          std::to_string(manifest->shapes.size()) +
          " shapes are unusable (each reported above); fix them, or pass --skip-bad to run on "
          "the other " +
          std::to_string(manifest->shapes.size() - problems.size());
      std::lock_guard lock(mutex_);
      refused_datasets_[name] = refusal;
      throw DatasetError(refusal);
    }
    drop_shapes(*manifest, problems);
  }
  std::lock_guard lock(mutex_);
  auto [it, inserted] = datasets_.emplace(name, std::move(manifest));
  return *it->second;
}

std::optional<SyntheticSummary> DatasetStore::synthetic_summary(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = synthetic_summaries_.find(name);
  if (it == synthetic_summaries_.end()) return std::nullopt;
  return it->second;
}

}  // namespace pr
