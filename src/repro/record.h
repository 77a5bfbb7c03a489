#pragma once
// The run record: a JSON file beside every table/figure saying how each number was made.
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "repro/table.h"

namespace pr {

// Program version, commit, dirty flag, compiler + flags, library versions (Eigen, CGAL, OpenMesh,
// SuiteSparse/CHOLMOD, Spectra, yaml-cpp, Ceres, TBB, fmt, nlohmann_json, PCL, Open3D if linked),
// BLAS in use, host name, OS, CPU model, core count. Used by `paper_repro env` and every record.
nlohmann::json environment_report();

// The .tex header for a run: version, commit and dirty flag from environment_report(). Without a
// git checkout the dirty flag is unknown; it is then reported as dirty, with a comment line saying so.
TexHeader make_tex_header(const std::string& config_path, const std::string& config_hash);

class StageTimer;

class RunRecord {
 public:
  RunRecord(std::string label, std::string kind);
  void set(const std::string& key, nlohmann::json value);  // top-level field
  nlohmann::json& at(const std::string& key);
  void add_stage_time(const std::string& stage, double seconds);  // accumulates, thread-safe
  // data_[group][key][field] += n (thread-safe), e.g. heat_solves.<dataset>.lu_fallbacks.
  void add_count(const std::string& group, const std::string& key, const std::string& field, std::int64_t n);
  // data_[group][key][field][subfield] += n, e.g. heat_solves.<dataset>.factorization.mumps_ldlt.
  void add_count(const std::string& group, const std::string& key, const std::string& field,
                 const std::string& subfield, std::int64_t n);
  nlohmann::json to_json() const;  // includes environment_report()
  std::string dump() const;        // pretty, stable key order

 private:
  nlohmann::json data_;
  std::map<std::string, double> stage_seconds_;
  mutable std::mutex mutex_;
};

// RAII: adds the elapsed wall time to record.add_stage_time(stage) on destruction.
class StageTimer {
 public:
  StageTimer(RunRecord& record, std::string stage);
  ~StageTimer();

 private:
  RunRecord& record_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pr
