#pragma once
// Dataset resolution for the workspace: a prepared dataset's manifest (its files checked first) or
// a built-in synthetic view (generated on first use), each opened once.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "data/manifest.h"
#include "data/synthetic.h"

namespace pr {

class RunRecord;

struct DatasetStoreOptions {
  std::filesystem::path data_root;   // prepared datasets: <data_root>/<name>/manifest.yaml
  std::filesystem::path cache_root;  // the generated synthetic benchmark lives under <cache_root>/synthetic
  SyntheticOptions synthetic;
  bool skip_bad = false;  // drop a prepared dataset's unusable shapes instead of refusing it
};

class DatasetStore {
 public:
  // Stage timings go to `*record` when it is set (the workspace's record, which the runner changes).
  DatasetStore(DatasetStoreOptions options, RunRecord* const& record);

  static bool is_synthetic_name(const std::string& name);

  // Why a dataset cannot be used ("" if it can).
  std::string unavailable_reason(const std::string& name) const;
  // The dataset's manifest; DatasetError if missing or refused (see Workspace::dataset).
  const Manifest& dataset(const std::string& name);
  // Generation summary of a synthetic view opened by dataset().
  std::optional<SyntheticSummary> synthetic_summary(const std::string& name) const;

 private:
  DatasetStoreOptions options_;
  RunRecord* const& record_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Manifest>> datasets_;
  std::map<std::string, std::string>
      refused_datasets_;  // name → why its manifest was refused (reported once)
  std::map<std::string, SyntheticSummary> synthetic_summaries_;
};

}  // namespace pr
