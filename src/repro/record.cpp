#include "repro/record.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

// Version macros only: none of these libraries is linked into pr_repro.
#include <CGAL/version.h>
#include <OpenMesh/Core/System/config.h>
#include <ceres/version.h>
#include <fmt/core.h>
#include <oneapi/tbb/version.h>
#include <suitesparse/cholmod.h>

#include "core/types.h"  // Eigen version macros
#include "repro/build_info.h"

namespace pr {
namespace {

using json = nlohmann::json;

// stdout of a shell command, or nullopt if it could not run or exited non-zero.
std::optional<std::string> run_command(const std::string& command, bool require_success = true) {
  FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string output;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (require_success && status != 0) return std::nullopt;
  return output;
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

std::string shell_quote(const std::string& s) {
  std::string quoted = "'";
  for (const char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Commit and dirty flag of the source tree now (the configure-time commit goes stale after a
// commit without re-running cmake); falls back to the build-time commit with dirty unknown.
void add_git_state(json& report) {
  const std::string source_dir = build_info::kSourceDir;
  std::error_code ec;
  std::optional<std::string> head;
  if (std::filesystem::is_directory(source_dir, ec)) {
    head = run_command("git -C " + shell_quote(source_dir) + " rev-parse HEAD");
  }
  if (head && !trim(*head).empty()) {
    report["commit"] = trim(*head);
    report["commit_source"] = "git";
    const auto status =
        run_command("git -C " + shell_quote(source_dir) + " status --porcelain --untracked-files=no");
    report["dirty"] = status ? json(!trim(*status).empty()) : json(nullptr);
  } else {
    report["commit"] = build_info::kCommit;
    report["commit_source"] = "build";
    const std::string dirty = build_info::kDirty;
    report["dirty"] = dirty == "true" ? json(true) : dirty == "false" ? json(false) : json(nullptr);
  }
}

// Libraries without a usable version macro (Spectra, yaml-cpp 0.7) and the ones pr_repro does
// not link (PCL, Open3D) are reported by their Debian package version.
void add_package_versions(json& libraries) {
  const std::vector<std::pair<std::string, std::string>> packages = {{"Spectra", "libspectra-dev"},
                                                                     {"yaml-cpp", "libyaml-cpp-dev"},
                                                                     {"PCL", "libpcl-dev"},
                                                                     {"Open3D", "libopen3d-dev"}};
  std::string command = "dpkg-query -W -f='${Package}\\t${Version}\\n'";
  for (const auto& entry : packages) command += " " + entry.second;
  std::map<std::string, std::string> installed;
  // dpkg-query exits non-zero when any package is missing but still lists the others.
  if (const auto output = run_command(command, false)) {
    std::istringstream lines(*output);
    std::string line;
    while (std::getline(lines, line)) {
      const auto tab = line.find('\t');
      if (tab != std::string::npos && !trim(line.substr(tab + 1)).empty()) {
        installed[line.substr(0, tab)] = trim(line.substr(tab + 1));
      }
    }
  }
  // Without the package here (the runtime image has no -dev packages), the version built against.
  std::map<std::string, std::string> at_build;
  std::istringstream built(build_info::kPackageVersions);
  for (std::string entry; std::getline(built, entry, ';');) {
    const auto equals = entry.find('=');
    if (equals != std::string::npos && equals + 1 < entry.size())
      at_build[entry.substr(0, equals)] = entry.substr(equals + 1);
  }
  for (const auto& [name, package] : packages) {
    if (const auto it = installed.find(package); it != installed.end()) {
      libraries[name] = it->second + " (" + package + ")";
    } else if (const auto built_it = at_build.find(package); built_it != at_build.end()) {
      libraries[name] = built_it->second + " (" + package + ", at build time)";
    } else {
      libraries[name] = "unknown";
    }
  }
}

std::string resolved_library(const std::string& path) {
  std::error_code ec;
  const auto resolved = std::filesystem::canonical(path, ec);
  return ec ? "unknown" : resolved.string();
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return trim(line.substr(colon + 1));
    }
  }
  return "unknown";
}

std::string distribution() {
  std::ifstream release("/etc/os-release");
  std::string line;
  while (std::getline(release, line)) {
    if (line.rfind("PRETTY_NAME=", 0) == 0) {
      std::string value = line.substr(12);
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
        value = value.substr(1, value.size() - 2);
      return value;
    }
  }
  return "unknown";
}

json compute_environment_report() {
  json report;
  report["program"] = "paper_repro";
  report["version"] = build_info::kVersion;
  report["release_date"] = build_info::kReleaseDate;
  add_git_state(report);
  report["build"] = {{"commit", build_info::kCommit},
                     {"compiler", build_info::kCompiler},
                     {"cxx_flags", trim(build_info::kCxxFlags)},
                     {"build_type", build_info::kBuildType}};

  json libraries;
  libraries["Eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                       std::to_string(EIGEN_MINOR_VERSION);
  libraries["CGAL"] = CGAL_VERSION_STR;
  libraries["OpenMesh"] = std::to_string((OM_VERSION & 0xf0000) >> 16) + "." +
                          std::to_string((OM_VERSION & 0x0ff00) >> 8) + "." +
                          std::to_string(OM_VERSION & 0x000ff);
  libraries["SuiteSparse"] = std::to_string(SUITESPARSE_MAIN_VERSION) + "." +
                             std::to_string(SUITESPARSE_SUB_VERSION) + "." +
                             std::to_string(SUITESPARSE_SUBSUB_VERSION);
  libraries["CHOLMOD"] = std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) +
                         "." + std::to_string(CHOLMOD_SUBSUB_VERSION);
  libraries["Ceres"] = CERES_VERSION_STRING;
  libraries["TBB"] = TBB_VERSION_STRING;
  libraries["fmt"] = std::to_string(FMT_VERSION / 10000) + "." + std::to_string(FMT_VERSION / 100 % 100) +
                     "." + std::to_string(FMT_VERSION % 100);
  libraries["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                               std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                               std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  add_package_versions(libraries);
  report["libraries"] = libraries;

  // Debian's alternatives decide which BLAS/LAPACK the shared libraries actually load.
  report["blas"] = resolved_library("/usr/lib/x86_64-linux-gnu/libblas.so.3");
  report["lapack"] = resolved_library("/usr/lib/x86_64-linux-gnu/liblapack.so.3");

  std::array<char, 256> host{};
  report["host"] = ::gethostname(host.data(), host.size() - 1) == 0 ? std::string(host.data()) : "unknown";
  struct utsname name {};
  report["os"] = ::uname(&name) == 0 ? std::string(name.sysname) + " " + name.release + " " + name.machine
                                     : std::string("unknown");
  report["distribution"] = distribution();
  report["cpu"] = cpu_model();
  report["cores"] = std::thread::hardware_concurrency();
  return report;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace

nlohmann::json environment_report() {
  // Computed once per process: it runs git and dpkg-query, and the answer does not change mid-run.
  static const json report = compute_environment_report();
  return report;
}

TexHeader make_tex_header(const std::string& config_path, const std::string& config_hash) {
  const json env = environment_report();
  TexHeader header;
  header.program_version = env["version"].get<std::string>();
  header.commit = env["commit"].get<std::string>();
  header.dirty = !env["dirty"].is_boolean() || env["dirty"].get<bool>();
  if (!env["dirty"].is_boolean()) {
    header.lines.push_back("dirty flag unknown: the source tree is not a readable git checkout");
  } else if (env["commit_source"] == "build") {
    header.lines.push_back(
        "commit and dirty flag as recorded at build time: the source tree is not a git checkout");
  }
  header.config_path = config_path;
  header.config_hash = config_hash;
  return header;
}

RunRecord::RunRecord(std::string label, std::string kind) {
  data_["label"] = std::move(label);
  data_["kind"] = std::move(kind);
  data_["created_utc"] = utc_now();
}

void RunRecord::set(const std::string& key, nlohmann::json value) {
  std::lock_guard lock(mutex_);
  data_[key] = std::move(value);
}

nlohmann::json& RunRecord::at(const std::string& key) {
  std::lock_guard lock(mutex_);
  return data_[key];
}

void RunRecord::add_stage_time(const std::string& stage, double seconds) {
  std::lock_guard lock(mutex_);
  stage_seconds_[stage] += seconds;
}

void RunRecord::add_count(const std::string& group, const std::string& key, const std::string& field,
                          std::int64_t n) {
  std::lock_guard lock(mutex_);
  json& count = data_[group][key][field];
  count = (count.is_number_integer() ? count.get<std::int64_t>() : 0) + n;
}

void RunRecord::add_count(const std::string& group, const std::string& key, const std::string& field,
                          const std::string& subfield, std::int64_t n) {
  std::lock_guard lock(mutex_);
  json& count = data_[group][key][field][subfield];
  count = (count.is_number_integer() ? count.get<std::int64_t>() : 0) + n;
}

nlohmann::json RunRecord::to_json() const {
  json out;
  {
    std::lock_guard lock(mutex_);
    out = data_;
    out["stage_seconds"] = stage_seconds_;
  }
  out["environment"] = environment_report();
  return out;
}

std::string RunRecord::dump() const { return to_json().dump(2) + "\n"; }

StageTimer::StageTimer(RunRecord& record, std::string stage)
    : record_(record), stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {}

StageTimer::~StageTimer() {
  try {
    record_.add_stage_time(stage_,
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  } catch (...) {
    // A destructor must not throw; losing one timing entry is better than terminating.
  }
}

}  // namespace pr
