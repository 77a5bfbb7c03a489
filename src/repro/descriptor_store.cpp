#include "repro/descriptor_store.h"

#include <algorithm>
#include <optional>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "descriptors/normalization.h"
#include "lift/lift.h"
#include "lift/npy.h"
#include "repro/cache.h"
#include "repro/record.h"
#include "repro/shard_policy.h"
#include "repro/stages.h"

namespace pr {
namespace {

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

Vec as_vec(const std::vector<double>& values) {
  return Eigen::Map<const Vec>(values.data(), static_cast<Eigen::Index>(values.size()));
}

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

// The spec's normalisation over a dataset's raw descriptors (dataset scope: z-score statistics
// pooled over `fit_indices`, all shapes if empty).
void normalize_descriptor_set(std::vector<Mat>& locals, NormalizationScope scope,
                              const std::vector<int>& fit_indices, const std::string& what) {
  switch (scope) {
    case NormalizationScope::none:
      break;
    case NormalizationScope::per_shape:
      for (Mat& X : locals) X = normalize_shape_descriptor(X, scope, what);
      break;
    case NormalizationScope::dataset: {
      std::vector<int> fit = fit_indices;
      if (fit.empty())
        for (std::size_t i = 0; i < locals.size(); ++i) fit.push_back(static_cast<int>(i));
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
}

constexpr std::size_t kRecentLocalsBytes = std::size_t{512} << 20;  // keeps peak memory well under 2 GiB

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

Mat compute_raw_descriptor(const ShapeGeometry& g, const Spectrum* spectrum, const DescriptorSpec& spec,
                           nlohmann::json* details) {
  if (spec.family() != DescriptorFamily::dgm) return compute_local_descriptor(g, spec, spectrum);
  const DgmResult result =
      spectrum ? compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm(), spectrum->values)
               : compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm());
  if (details) *details = dgm_details_of(result);  // the blob format of DgmDetails' to_json
  return result.moments;
}

std::string raw_descriptor_key(const std::string& mesh, const DescriptorSpec& spec) {
  return cache_key(descriptor_stage(spec.family()), spec.stage_version(), spec.raw_key_json(), {mesh});
}

std::string raw_descriptor_key(const std::string& mesh, Eigen::Index vertices, const DescriptorSpec& spec) {
  return cache_key(descriptor_stage(spec.family()), spec.stage_version(), spec.raw_key_json(vertices),
                   {mesh});
}

std::string raw_descriptor_key(const ShapeGeometry& g, const DescriptorSpec& spec) {
  return raw_descriptor_key(g.hash, g.mesh.num_vertices(), spec);
}

DescriptorStore::DescriptorStore(Cache& cache, GeometryCache& geometry, const ShardPolicy& shards,
                                 RunRecord* const& record)
    : cache_(cache),
      geometry_(geometry),
      shards_(shards),
      record_(record),
      recent_(kRecentLocalsBytes, [](const std::vector<Mat>& locals) {
        std::size_t bytes = 0;
        for (const Mat& m : locals) bytes += sizeof(double) * static_cast<std::size_t>(m.size());
        return bytes;
      }) {}

std::vector<std::string> DescriptorStore::descriptor_keys(const Manifest& dataset,
                                                          const DescriptorSpec& spec) {
  std::vector<std::string> keys(dataset.shapes.size());
  parallel_for(keys.size(), [&](std::size_t i) { keys[i] = descriptor_key(dataset, i, spec); });
  return keys;
}

std::string DescriptorStore::descriptor_key(const Manifest& dataset, std::size_t index,
                                            const DescriptorSpec& spec) {
  if (is_external_lift(spec))  // fitted models downstream refresh when a feature file changes
    return cache_key(
        stages::kLiftDescriptor, spec.stage_version(), spec.raw_key_json(),
        {geometry_.geometry(dataset, index).hash, sha256_file(external_lift_path(dataset, index, spec))});
  return raw_descriptor_key(geometry_.geometry(dataset, index), spec);
}

Mat DescriptorStore::raw_local_descriptor(const Manifest& dataset, std::size_t index,
                                          const DescriptorSpec& spec) {
  if (is_moment_subset(spec))
    return select_moments(raw_local_descriptor(dataset, index, with_all_moments(spec)), spec);
  const ShapeGeometry& g = geometry_.geometry(dataset, index);
  // Feature files are read directly (not cached): cheap, and never stale when a file is replaced.
  if (is_external_lift(spec))
    return read_npy_matrix(external_lift_path(dataset, index, spec), g.mesh.num_vertices());
  return cached_raw_descriptor(g, spec, &dataset.name);
}

Mat DescriptorStore::raw_local_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec) {
  return cached_raw_descriptor(g, spec, nullptr);
}

Mat DescriptorStore::cached_raw_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec,
                                           const std::string* heat_solves_dataset) {
  if (is_moment_subset(spec))
    return select_moments(cached_raw_descriptor(g, with_all_moments(spec), heat_solves_dataset), spec);
  const std::string key = raw_descriptor_key(g, spec);
  nlohmann::json details;
  Mat raw = cache_.matrix(descriptor_stage(spec.family()), key, [&] {
    std::shared_ptr<const Spectrum> spectrum;
    if (spec.needs_spectrum()) spectrum = geometry_.spectrum(g, spec.spectrum(), spec.mass);
    Mat computed = compute_raw_descriptor(g, spectrum.get(), spec, &details);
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

DgmDetails DescriptorStore::dgm_details(const Manifest& dataset, std::size_t index,
                                        const DescriptorSpec& spec) {
  if (is_moment_subset(spec)) return dgm_details(dataset, index, with_all_moments(spec));  // same fields
  const ShapeGeometry& g = geometry_.geometry(dataset, index);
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
  if (spec.needs_spectrum()) spectrum = geometry_.spectrum(dataset, index, spec.spectrum(), spec.mass);
  compute_raw_descriptor(g, spectrum.get(), spec, &details);
  cache_.store_blob(stages::kDgmDetails, key, details.dump());
  return details.get<DgmDetails>();
}

std::vector<DgmDetails> DescriptorStore::all_dgm_details(const Manifest& dataset,
                                                         const DescriptorSpec& spec) {
  std::vector<DgmDetails> details(dataset.shapes.size());
  Progress progress("DGM details " + dataset.name, details.size(), "shapes");
  parallel_for(details.size(), [&](std::size_t i) {
    details[i] = dgm_details(dataset, i, spec);
    progress.tick();
  });
  return details;
}

std::vector<Mat> DescriptorStore::local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                                    const std::vector<int>& fit_indices) {
  const std::size_t n = dataset.shapes.size();
  std::vector<Mat> locals(n);
  std::optional<StageTimer> timer;
  if (record_) timer.emplace(*record_, "descriptors:" + to_string(spec.family()) + ":" + dataset.name);
  {
    Progress progress("descriptors " + to_string(spec.family()) + " " + dataset.name, n, "shapes");
    parallel_for(n, [&](std::size_t i) {
      if (shards_.owns(i)) locals[i] = raw_local_descriptor(dataset, i, spec);
      progress.tick();
    });
  }
  if (shards_.sharded())
    shards_.fill_unowned(
        locals, [&](std::size_t i) { return geometry_.vertex_count(dataset, i); },
        [&](std::size_t i) -> std::optional<Mat> {
          if (is_external_lift(spec)) return raw_local_descriptor(dataset, i, spec);  // a file read, no work
          const DescriptorSpec base = is_moment_subset(spec) ? with_all_moments(spec) : spec;
          std::optional<Mat> hit =
              cache_.load_matrix(descriptor_stage(base.family()), descriptor_key(dataset, i, base));
          if (hit && is_moment_subset(spec)) return select_moments(*hit, spec);
          return hit;
        },
        [&](std::size_t i) { return raw_local_descriptor(dataset, i, spec); });
  normalize_descriptor_set(locals, spec.normalization, fit_indices, dataset.name);
  return locals;
}

}  // namespace pr
