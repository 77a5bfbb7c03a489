#include "repro/workspace.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <optional>
#include <set>

#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "descriptors/normalization.h"
#include "lift/lift.h"
#include "lift/npy.h"
#include "mesh/geometry.h"
#include "repro/record.h"
#include "repro/stages.h"

namespace pr {
namespace {

constexpr int kSpectrumStageVersion = 1;
constexpr int kPerturbedMeshStageVersion = 1;  // bump when src/perturb changes its output
constexpr int kExtractionTimingStageVersion = 1;
constexpr std::size_t kRecentLocalsBytes = std::size_t{512} << 20;  // keeps peak memory well under 2 GiB
constexpr std::size_t kPerturbedSpectraBytes = std::size_t{192}
                                               << 20;  // ~150 shapes of 3,400 vertices × 48 pairs

std::string shape_spectrum_key(const ShapeGeometry& g, const SpectrumOptions& o, MassType mass) {
  const nlohmann::json config = {{"count", o.count},
                                 {"shift", o.shift},
                                 {"tolerance", o.tolerance},
                                 {"mass", mass == MassType::voronoi ? "voronoi" : "barycentric"}};
  return cache_key(stages::kSpectrum, kSpectrumStageVersion, config, {g.hash});
}

// Spectrum <-> one matrix: row 0 holds the eigenvalues, rows 1..n the eigenvectors.
Mat pack_spectrum(const Spectrum& s) {
  Mat packed(s.vectors.rows() + 1, s.vectors.cols());
  packed.row(0) = s.values.transpose();
  packed.bottomRows(s.vectors.rows()) = s.vectors;
  return packed;
}

Spectrum unpack_spectrum(const Mat& packed) {
  Spectrum s;
  s.values = packed.row(0).transpose();
  s.vectors = packed.bottomRows(packed.rows() - 1);
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string host_name() {
  std::array<char, 256> host{};
  return ::gethostname(host.data(), host.size() - 1) == 0 ? std::string(host.data()) : "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

bool is_external_lift(const DescriptorSpec& spec) {
  return spec.family() == DescriptorFamily::lift && spec.lift().source == LiftSource::file;
}

// tab:foundation-probe: the per-vertex feature file of a dataset shape (src/lift/npy.h), or the
// DatasetError tables print as "not available: needs <provider> features".
std::filesystem::path external_lift_path(const Manifest& dataset, std::size_t index,
                                         const DescriptorSpec& spec) {
  const std::filesystem::path path =
      external_feature_path(dataset.folder, spec.lift().feature_name, dataset.shapes.at(index).id);
  if (!std::filesystem::exists(path))
    throw DatasetError("not available: needs " + spec.lift().provider + " features (" + path.string() + ")");
  return path;
}

}  // namespace

Mat normalize_shape_descriptor(const Mat& raw, NormalizationScope scope, const std::string& what) {
  switch (scope) {
    case NormalizationScope::none:
      return raw;
    case NormalizationScope::per_shape:
      return zscore_signed_log(raw);
    default:
      throw InvalidInputError(what + ": normalisation '" + to_string(scope) +
                              "' is fitted on a dataset; use none or per_shape");
  }
}

ShapeGeometry make_geometry(TriMesh mesh) {
  ShapeGeometry g;
  g.hash = mesh_hash(mesh);
  g.L = cotan_stiffness(mesh);
  g.mass_barycentric = lumped_mass(mesh, MassType::barycentric);
  g.mass_voronoi = lumped_mass(mesh, MassType::voronoi);
  g.graph = edge_graph(mesh);
  g.mesh = std::move(mesh);
  return g;
}

Spectrum compute_shape_spectrum(const ShapeGeometry& g, const SpectrumOptions& options, MassType mass) {
  return compute_spectrum(g.L, g.mass(mass), options);
}

namespace {
Vec as_vec(const std::vector<double>& values) {
  return Eigen::Map<const Vec>(values.data(), static_cast<Eigen::Index>(values.size()));
}
}  // namespace

Mat compute_local_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec, const Spectrum* spectrum) {
  Spectrum owned;
  if (spec.needs_spectrum() && spectrum == nullptr) {
    owned = compute_shape_spectrum(g, spec.spectrum(), spec.mass);
    spectrum = &owned;
  }
  switch (spec.family()) {
    case DescriptorFamily::dgm:
      return spectrum
                 ? compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm(), spectrum->values).moments
                 : compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm()).moments;
    // The signatures see the spectrum as the eigensolver would have returned it (spec.spectrum_sign()).
    case DescriptorFamily::hks:
      return hks(solver_spectrum(*spectrum, spec.spectrum_sign()), spec.hks());
    case DescriptorFamily::wks:
      return wks(solver_spectrum(*spectrum, spec.spectrum_sign()), spec.wks());
    case DescriptorFamily::sihks:
      return sihks(solver_spectrum(*spectrum, spec.spectrum_sign()), spec.sihks());
    case DescriptorFamily::gmsd: {
      const Spectrum solved = solver_spectrum(*spectrum, spec.spectrum_sign());
      const GmsdSpec& options = spec.gmsd();
      const Mat signature = std::holds_alternative<HksSpec>(options.signature)
                                ? hks(solved, std::get<HksSpec>(options.signature))
                                : wks(solved, std::get<WksSpec>(options.signature));
      return gmsd(signature, g.graph, g.mass(spec.mass), options.options());
    }
    case DescriptorFamily::hks_cheb: {
      const HksChebyshevSpec& options = spec.hks_chebyshev();
      return hks_chebyshev(g.L, g.mass(spec.mass), as_vec(options.times), options);
    }
    case DescriptorFamily::hks_pade: {
      const HksPadeSpec& options = spec.hks_pade();
      return hks_pade(g.L, g.mass(spec.mass), as_vec(options.times), options);
    }
    case DescriptorFamily::hks_mr: {
      const HksMultiresolutionSpec& options = spec.hks_multiresolution();
      return hks_multiresolution(g.mesh, g.graph, g.L, g.mass(spec.mass), as_vec(options.times), options);
    }
    case DescriptorFamily::lift:
      if (spec.lift().source == LiftSource::normals) return lifted_normals(g.mesh, spec.lift().view);
      // External features exist only for the dataset shapes they were made for (raw_local_descriptor).
      throw DatasetError("not available: needs " + spec.lift().provider +
                         " features (no per-vertex file for a mesh " + "outside a dataset's features/" +
                         spec.lift().feature_name + " folder, e.g. a perturbed shape)");
  }
  throw std::logic_error("unknown descriptor family");
}

Workspace::Workspace(WorkspaceOptions options, RunRecord* record)
    : options_(std::move(options)),
      cache_(options_.cache_root / "entries", options_.use_cache),
      record_(record),
      perturbed_spectra_(kPerturbedSpectraBytes, [](const Spectrum& s) {
        return sizeof(double) * static_cast<std::size_t>(s.vectors.size() + s.values.size());
      }) {
  if (options_.shard_count < 1 || options_.shard_index < 0 || options_.shard_index >= options_.shard_count)
    throw InvalidInputError("--shard " + std::to_string(options_.shard_index) + "/" +
                            std::to_string(options_.shard_count) + ": expected i/n with 0 <= i < n");
  // A shard's models (codebooks, ...) may be fitted on stand-ins: only real extractions are kept.
  if (sharded())
    cache_.restrict_writes([](const std::string& stage) {
      return is_descriptor_stage(stage) || stage == stages::kSpectrum || stage == stages::kEigenvalues ||
             stage == stages::kDgmDetails || stage == stages::kPerturbedMesh;
    });
}

void Workspace::fill_unowned(const Manifest& dataset, std::vector<Mat>& locals,
                             const std::function<std::optional<Mat>(std::size_t)>& cached,
                             const std::function<Mat(std::size_t)>& compute) {
  std::optional<std::size_t> model;
  for (std::size_t i = 0; i < locals.size() && !model; ++i)
    if (owns(i)) model = i;
  if (!model && !locals.empty()) {
    locals[0] = compute(0);
    model = 0;
  }
  for (std::size_t i = 0; i < locals.size(); ++i) {
    if (owns(i) || (model && i == *model)) continue;
    if (std::optional<Mat> hit = cached(i)) {
      locals[i] = std::move(*hit);
      continue;
    }
    const Mat& source = locals[*model];
    const auto rows =
        static_cast<Eigen::Index>(dataset.shapes[i].vertices > 0 ? dataset.shapes[i].vertices
                                                                 : geometry(dataset, i).mesh.num_vertices());
    Mat stand_in(rows, source.cols());
    for (Eigen::Index r = 0; r < rows; ++r) stand_in.row(r) = source.row(r % source.rows());
    locals[i] = std::move(stand_in);
  }
}

bool Workspace::is_synthetic_name(const std::string& name) {
  for (const auto& view : kSyntheticViews)
    if (view == name) return true;
  return false;
}

std::string Workspace::unavailable_reason(const std::string& name) const {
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

const Manifest& Workspace::dataset(const std::string& name) {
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
    if (record_) record_->add_stage_time("synthetic:" + name, seconds_since(start));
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

std::optional<SyntheticSummary> Workspace::synthetic_summary(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = synthetic_summaries_.find(name);
  if (it == synthetic_summaries_.end()) return std::nullopt;
  return it->second;
}

const ShapeGeometry& Workspace::geometry(const Manifest& dataset, std::size_t index) {
  const std::string key = dataset.name + "/" + std::to_string(index);
  std::mutex* shape_lock;
  {
    std::lock_guard lock(mutex_);
    auto it = geometry_.find(key);
    if (it != geometry_.end()) return *it->second;
    shape_lock = &geometry_locks_[key];
  }
  std::lock_guard shape_guard(*shape_lock);  // one loader per shape; others wait for it
  {
    std::lock_guard lock(mutex_);
    auto it = geometry_.find(key);
    if (it != geometry_.end()) return *it->second;
  }
  const auto start = std::chrono::steady_clock::now();
  auto g = std::make_shared<const ShapeGeometry>(make_geometry(load_shape(dataset, index)));
  if (record_) record_->add_stage_time("load+operators", seconds_since(start));
  std::lock_guard lock(mutex_);
  return *geometry_.emplace(key, std::move(g)).first->second;
}

std::shared_ptr<const Spectrum> Workspace::spectrum(const Manifest& dataset, std::size_t index,
                                                    const SpectrumOptions& options, MassType mass) {
  return spectrum(geometry(dataset, index), options, mass);
}

std::shared_ptr<const Spectrum> Workspace::spectrum(const ShapeGeometry& g, const SpectrumOptions& options,
                                                    MassType mass) {
  const Mat packed = cache_.matrix(stages::kSpectrum, shape_spectrum_key(g, options, mass),
                                   [&] { return pack_spectrum(compute_shape_spectrum(g, options, mass)); });
  return std::make_shared<const Spectrum>(unpack_spectrum(packed));
}

Vec Workspace::eigenvalues(const Manifest& dataset, std::size_t index, const SpectrumOptions& options,
                           MassType mass) {
  const ShapeGeometry& g = geometry(dataset, index);
  const std::string key =
      cache_key(stages::kEigenvalues, kSpectrumStageVersion, {{"of", shape_spectrum_key(g, options, mass)}});
  const Mat values = cache_.matrix(
      stages::kEigenvalues, key, [&] { return Mat(this->spectrum(dataset, index, options, mass)->values); });
  return values.col(0);
}

std::string Workspace::raw_descriptor_key(const ShapeGeometry& g, const DescriptorSpec& spec) const {
  return cache_key(descriptor_stage(spec.family()), descriptor_stage_version(spec.family()),
                   spec.raw_key_json(g.mesh.num_vertices()), {g.hash});
}

Mat Workspace::compute_raw(const ShapeGeometry& g, const Spectrum* spectrum, const DescriptorSpec& spec,
                           nlohmann::json* details) const {
  if (spec.family() != DescriptorFamily::dgm) return compute_local_descriptor(g, spec, spectrum);
  const DgmResult result =
      spectrum ? compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm(), spectrum->values)
               : compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm());
  if (details) *details = dgm_details_of(result);  // the blob format of DgmDetails' to_json
  return result.moments;
}

std::vector<std::string> Workspace::descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec) {
  std::vector<std::string> keys(dataset.shapes.size());
  parallel_for(keys.size(), [&](std::size_t i) { keys[i] = descriptor_key(dataset, i, spec); });
  return keys;
}

std::string Workspace::spectrum_key(const Manifest& dataset, std::size_t index,
                                    const SpectrumOptions& options, MassType mass) {
  return shape_spectrum_key(geometry(dataset, index), options, mass);
}

namespace {

// Run record: per dataset, the DGM shapes used, their Eq. 1 scale solves and how many of those the
// LDLᵀ check sent to UMFPACK LU (from the stored details when the descriptor came from the cache).
void count_heat_solves(RunRecord* record, const std::string& dataset, const nlohmann::json& details) {
  if (record == nullptr) return;
  if (!details.is_object() || !details.contains("heat_solves")) {  // a cache entry without them
    record->add_count("heat_solves", dataset, "shapes_without_details", 1);
    return;
  }
  std::int64_t fallbacks = 0;
  for (const nlohmann::json& solve : details["heat_solves"]) {
    fallbacks += solve.value("lu_fallback", false) ? 1 : 0;
    record->add_count("heat_solves", dataset, "factorization", solve.value("factorization", "unknown"), 1);
  }
  if (details["heat_solves"].empty()) return;  // distance fields: no heat system
  record->add_count("heat_solves", dataset, "shapes", 1);
  record->add_count("heat_solves", dataset, "scale_solves",
                    static_cast<std::int64_t>(details["heat_solves"].size()));
  record->add_count("heat_solves", dataset, "lu_fallbacks", fallbacks);
}

}  // namespace

std::string Workspace::descriptor_key(const Manifest& dataset, std::size_t index,
                                      const DescriptorSpec& spec) {
  if (is_external_lift(spec))  // fitted models downstream refresh when a feature file changes
    return cache_key(stages::kLiftDescriptor, descriptor_stage_version(spec.family()), spec.raw_key_json(),
                     {geometry(dataset, index).hash, sha256_file(external_lift_path(dataset, index, spec))});
  return raw_descriptor_key(geometry(dataset, index), spec);
}

namespace {

// A DGM moment subset is a column selection of the all-moments descriptor (seed_moments computes
// each moment independently, so the selection is bit-identical): one field computation serves
// every subset of tab:moment-tensor.
bool is_moment_subset(const DescriptorSpec& spec) {
  return spec.family() == DescriptorFamily::dgm && spec.dgm().moments != kAllMoments;
}

DescriptorSpec with_all_moments(const DescriptorSpec& spec) {
  DescriptorSpec full = spec;
  full.dgm().moments = kAllMoments;
  return full;
}

Mat select_moments(const Mat& full, const DescriptorSpec& spec) {
  const auto all = static_cast<Eigen::Index>(kAllMoments.size());
  const auto scales =
      static_cast<Eigen::Index>(spec.dgm().heat.scales.size());  // adaptive scales keep the count
  const Eigen::Index tensor_columns = full.cols() - all * scales;
  Mat out(full.rows(), static_cast<Eigen::Index>(spec.dgm().moments.size()) * scales + tensor_columns);
  Eigen::Index at = 0;
  for (Eigen::Index s = 0; s < scales; ++s)
    for (const Moment m : spec.dgm().moments) {
      const auto position = std::find(kAllMoments.begin(), kAllMoments.end(), m) - kAllMoments.begin();
      out.col(at++) = full.col(s * all + position);
    }
  out.rightCols(tensor_columns) = full.rightCols(tensor_columns);
  return out;
}

}  // namespace

Mat Workspace::raw_local_descriptor(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  if (is_moment_subset(spec))
    return select_moments(raw_local_descriptor(dataset, index, with_all_moments(spec)), spec);
  const ShapeGeometry& g = geometry(dataset, index);
  // Feature files are read directly (not cached): cheap, and never stale when a file is replaced.
  if (is_external_lift(spec))
    return read_npy_matrix(external_lift_path(dataset, index, spec), g.mesh.num_vertices());
  return cached_raw_descriptor(g, spec, &dataset.name);
}

Mat Workspace::raw_local_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec) {
  return cached_raw_descriptor(g, spec, nullptr);
}

Mat Workspace::cached_raw_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec,
                                     const std::string* heat_solves_dataset) {
  if (is_moment_subset(spec))
    return select_moments(cached_raw_descriptor(g, with_all_moments(spec), heat_solves_dataset), spec);
  const std::string key = raw_descriptor_key(g, spec);
  nlohmann::json details;
  Mat raw = cache_.matrix(descriptor_stage(spec.family()), key, [&] {
    std::shared_ptr<const Spectrum> spectrum;
    if (spec.needs_spectrum()) spectrum = this->spectrum(g, spec.spectrum(), spec.mass);
    Mat computed = compute_raw(g, spectrum.get(), spec, &details);
    // Details before the descriptor: a run killed in between must not leave a descriptor without them.
    if (!details.is_null()) cache_.store_blob(stages::kDgmDetails, key, details.dump());
    return computed;
  });
  if (spec.family() == DescriptorFamily::dgm && record_ && heat_solves_dataset) {
    if (details.is_null())
      if (auto blob = cache_.load_blob(stages::kDgmDetails, key)) details = nlohmann::json::parse(*blob);
    count_heat_solves(record_, *heat_solves_dataset, details);
  }
  return raw;
}

DgmDetails Workspace::dgm_details(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  if (is_moment_subset(spec)) return dgm_details(dataset, index, with_all_moments(spec));  // same fields
  const ShapeGeometry& g = geometry(dataset, index);
  const std::string key = raw_descriptor_key(g, spec);
  if (auto blob = cache_.load_blob(stages::kDgmDetails, key))
    return nlohmann::json::parse(*blob).get<DgmDetails>();
  // A missing descriptor is computed (and cached) with its details in one go.
  if (!cache_.load_matrix(descriptor_stage(spec.family()), key)) {
    raw_local_descriptor(dataset, index, spec);
    if (auto blob = cache_.load_blob(stages::kDgmDetails, key))
      return nlohmann::json::parse(*blob).get<DgmDetails>();
  }
  nlohmann::json details;
  std::shared_ptr<const Spectrum> spectrum;
  if (spec.needs_spectrum()) spectrum = this->spectrum(dataset, index, spec.spectrum(), spec.mass);
  compute_raw(g, spectrum.get(), spec, &details);
  cache_.store_blob(stages::kDgmDetails, key, details.dump());
  return details.get<DgmDetails>();
}

std::vector<DgmDetails> Workspace::all_dgm_details(const Manifest& dataset, const DescriptorSpec& spec) {
  std::vector<DgmDetails> details(dataset.shapes.size());
  Progress progress("DGM details " + dataset.name, details.size(), "shapes");
  parallel_for(details.size(), [&](std::size_t i) {
    details[i] = dgm_details(dataset, i, spec);
    progress.tick();
  });
  return details;
}

std::vector<Mat> Workspace::local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                              const std::vector<int>& fit_indices) {
  const std::size_t n = dataset.shapes.size();
  std::vector<Mat> locals(n);
  std::optional<StageTimer> timer;
  if (record_) timer.emplace(*record_, "descriptors:" + to_string(spec.family()) + ":" + dataset.name);
  {
    Progress progress("descriptors " + to_string(spec.family()) + " " + dataset.name, n, "shapes");
    parallel_for(n, [&](std::size_t i) {
      if (owns(i)) locals[i] = raw_local_descriptor(dataset, i, spec);
      progress.tick();
    });
  }
  if (sharded())
    fill_unowned(
        dataset, locals,
        [&](std::size_t i) -> std::optional<Mat> {
          if (is_external_lift(spec)) return raw_local_descriptor(dataset, i, spec);  // a file read, no work
          const DescriptorSpec base = is_moment_subset(spec) ? with_all_moments(spec) : spec;
          std::optional<Mat> hit =
              cache_.load_matrix(descriptor_stage(base.family()), descriptor_key(dataset, i, base));
          if (hit && is_moment_subset(spec)) return select_moments(*hit, spec);
          return hit;
        },
        [&](std::size_t i) { return raw_local_descriptor(dataset, i, spec); });
  switch (spec.normalization) {
    case NormalizationScope::none:
      break;
    case NormalizationScope::per_shape:
      for (Mat& X : locals) X = normalize_shape_descriptor(X, spec.normalization, dataset.name);
      break;
    case NormalizationScope::dataset: {
      std::vector<int> fit = fit_indices;
      if (fit.empty())
        for (std::size_t i = 0; i < n; ++i) fit.push_back(static_cast<int>(i));
      Eigen::Index rows = 0;
      for (int i : fit) rows += locals[static_cast<std::size_t>(i)].rows();
      Mat pooled(rows, locals.front().cols());
      Eigen::Index at = 0;
      for (int i : fit) {
        const Mat& X = locals[static_cast<std::size_t>(i)];
        pooled.middleRows(at, X.rows()) = X;
        at += X.rows();
      }
      const FeatureStandardizer standardizer = FeatureStandardizer::fit(pooled);
      for (Mat& X : locals) X = signed_log(standardizer.apply(X));
      break;
    }
    case NormalizationScope::pca_whiten: {
      std::vector<Mat> blocks;
      if (fit_indices.empty())
        blocks = locals;
      else
        for (int i : fit_indices) blocks.push_back(locals[static_cast<std::size_t>(i)]);
      const PcaWhitener whitener = PcaWhitener::fit(blocks);
      for (Mat& X : locals) X = whitener.apply(X);
      break;
    }
  }
  return locals;
}

std::string Workspace::perturbed_mesh_key(const ShapeGeometry& clean,
                                          const Perturbation& perturbation) const {
  nlohmann::json config = {{"kind", to_string(perturbation.kind)},
                           {"severity", perturbation.severity},
                           {"seed", perturbation.seed}};
  if (!perturbation.rescale_to_unit_area) config["rescale"] = "none";  // absent by default: keys unchanged
  return cache_key(stages::kPerturbedMesh, kPerturbedMeshStageVersion, config, {clean.hash});
}

std::vector<std::string> Workspace::perturbed_descriptor_keys(const Manifest& dataset,
                                                              const DescriptorSpec& spec,
                                                              const Perturbation& perturbation) {
  std::vector<std::string> keys(dataset.shapes.size());
  parallel_for(keys.size(), [&](std::size_t i) {
    const ShapeGeometry& clean = geometry(dataset, i);
    const std::string mesh = perturbation.severity == identity_severity(perturbation.kind)
                                 ? clean.hash
                                 : perturbed_mesh_key(clean, perturbation);
    keys[i] = cache_key(descriptor_stage(spec.family()), descriptor_stage_version(spec.family()),
                        spec.raw_key_json(), {mesh});
  });
  return keys;
}

std::shared_ptr<const std::vector<Mat>> Workspace::recent_locals(
    const std::string& key, const std::function<std::vector<Mat>()>& load) {
  {
    std::lock_guard lock(recent_mutex_);
    for (auto it = recent_.begin(); it != recent_.end(); ++it)
      if (it->first == key) {
        auto hit = *it;
        recent_.erase(it);
        recent_.push_back(hit);
        return hit.second;
      }
  }
  auto loaded = std::make_shared<const std::vector<Mat>>(load());
  const auto bytes_of = [](const std::vector<Mat>& locals) {
    std::size_t bytes = 0;
    for (const Mat& m : locals) bytes += sizeof(double) * static_cast<std::size_t>(m.size());
    return bytes;
  };
  std::lock_guard lock(recent_mutex_);
  recent_.emplace_back(key, loaded);
  std::size_t total = 0;
  for (const auto& [k, locals] : recent_) total += bytes_of(*locals);
  while (recent_.size() > 1 && total > kRecentLocalsBytes) {  // least recently used first
    total -= bytes_of(*recent_.front().second);
    recent_.erase(recent_.begin());
  }
  return loaded;
}

TriMesh Workspace::perturbed_mesh(const Manifest& dataset, std::size_t index,
                                  const Perturbation& perturbation) {
  const ShapeGeometry& clean = geometry(dataset, index);
  // The identity severity is the clean shape itself, bit for bit (no re-normalisation round-off),
  // so a frozen encoder reproduces the clean scores exactly.
  if (perturbation.severity == identity_severity(perturbation.kind)) return clean.mesh;
  const std::string key = perturbed_mesh_key(clean, perturbation);
  return cache_.mesh(stages::kPerturbedMesh, key, [&] {
    // Each shape gets its own seed stream, so a shape's perturbation does not depend on the others.
    Perturbation own = perturbation;
    own.seed = Rng(perturbation.seed).split(index).next_u64();
    TriMesh mesh = apply_perturbation(clean.mesh, own);
    if (perturbation.rescale_to_unit_area) center_and_normalize_area(mesh);
    return mesh;
  });
}

std::vector<Mat> Workspace::perturbed_local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                                        const Perturbation& perturbation) {
  const std::string what = "perturbed descriptors of " + dataset.name;
  if (spec.normalization != NormalizationScope::none && spec.normalization != NormalizationScope::per_shape)
    normalize_shape_descriptor(Mat(), spec.normalization, what);  // throws: fitted scopes, before any work
  const std::size_t n = dataset.shapes.size();
  std::vector<Mat> locals(n);
  std::optional<StageTimer> timer;
  if (record_) timer.emplace(*record_, "perturbed:" + to_string(perturbation.kind) + ":" + dataset.name);
  Progress progress("perturbed " + to_string(perturbation.kind) + " " +
                        std::to_string(perturbation.severity).substr(0, 4) + " " + to_string(spec.family()) +
                        " " + dataset.name,
                    n, "shapes");
  auto key_of = [&](const TriMesh& mesh) {
    return cache_key(descriptor_stage(spec.family()), descriptor_stage_version(spec.family()),
                     spec.raw_key_json(mesh.num_vertices()), {mesh_hash(mesh)});
  };
  auto extract = [&](std::size_t i) {
    TriMesh mesh = perturbed_mesh(dataset, i, perturbation);
    const std::string key = key_of(mesh);
    return cache_.matrix(descriptor_stage(spec.family()), key, [&] {
      const ShapeGeometry g = make_geometry(std::move(mesh));
      std::shared_ptr<const Spectrum> spectrum;
      if (spec.needs_spectrum())
        spectrum = perturbed_spectra_.get(shape_spectrum_key(g, spec.spectrum(), spec.mass), [&] {
          return compute_shape_spectrum(g, spec.spectrum(), spec.mass);
        });
      return compute_raw(g, spectrum.get(), spec, nullptr);
    });
  };
  parallel_for(n, [&](std::size_t i) {
    if (owns(i)) locals[i] = extract(i);
    progress.tick();
  });
  if (sharded())
    fill_unowned(
        dataset, locals,
        [&](std::size_t i) {
          return cache_.load_matrix(descriptor_stage(spec.family()),
                                    key_of(perturbed_mesh(dataset, i, perturbation)));
        },
        extract);
  for (Mat& X : locals) X = normalize_shape_descriptor(X, spec.normalization, what);
  return locals;
}

double Workspace::time_extraction(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  if (!owns(index)) return 0.0;  // a shard times (and so extracts) only its own shapes
  TriMesh mesh = geometry(dataset, index).mesh;
  // Timed from the loaded mesh: operator assembly, spectrum (spectral families) and descriptor.
  const auto start = std::chrono::steady_clock::now();
  const ShapeGeometry g = make_geometry(std::move(mesh));
  Spectrum spectrum;
  if (spec.needs_spectrum()) spectrum = compute_shape_spectrum(g, spec.spectrum(), spec.mass);
  nlohmann::json details;
  const Mat descriptor = compute_raw(g, spec.needs_spectrum() ? &spectrum : nullptr, spec, &details);
  const double seconds = seconds_since(start);
  if (descriptor.rows() != g.mesh.num_vertices())
    throw std::logic_error("descriptor has the wrong row count");
  // The timed computation is the same one the cache would run, so keep its result: a table that
  // both times and evaluates a method then extracts each timed shape once.
  const std::string key = raw_descriptor_key(g, spec);
  const std::string stage = descriptor_stage(spec.family());
  if (!cache_.load_matrix(stage, key)) {
    if (!details.is_null())
      cache_.store_blob(stages::kDgmDetails, key, details.dump());  // details first, as above
    cache_.store_matrix(stage, key, descriptor);
  }
  return seconds;
}

ExtractionTiming Workspace::extraction_timing(const Manifest& dataset, std::size_t index,
                                              const DescriptorSpec& spec) {
  const std::string stage = stages::kExtractionTiming;
  // What time_extraction measures is fixed by the descriptor it computes: the descriptor key
  // (mesh hash + canonical spec + descriptor version) identifies the measurement.
  const std::string key = cache_key(stage, kExtractionTimingStageVersion,
                                    {{"measures", "operators + spectrum (spectral families) + descriptor"}},
                                    {descriptor_key(dataset, index, spec)});
  const auto parse = [](const nlohmann::json& j, bool reused) {
    ExtractionTiming timing;
    timing.seconds = j.at("seconds").get<double>();
    timing.host = j.at("host").get<std::string>();
    timing.measured_utc = j.at("measured_utc").get<std::string>();
    timing.threads = j.at("threads").get<int>();
    timing.reused = reused;
    return timing;
  };
  bool measured = false;
  const auto measure = [&]() -> nlohmann::json {
    measured = true;
    const double seconds = time_extraction(dataset, index, spec);
    return {{"seconds", seconds},
            {"host", host_name()},
            {"measured_utc", utc_now()},
            {"threads", thread_count()}};
  };
  // A shard times only its own shapes; it neither waits for nor writes the others' timings.
  if (!owns(index)) {
    if (auto hit = cache_.load_json(stage, key)) return parse(*hit, true);
    return ExtractionTiming{};
  }
  if (options_.retime) {
    const nlohmann::json fresh = measure();
    cache_.store_json(stage, key, fresh);
    return parse(fresh, false);
  }
  const nlohmann::json entry = cache_.json(stage, key, measure);
  return parse(entry, !measured);
}

}  // namespace pr
