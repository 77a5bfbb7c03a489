#include "repro/perturbed_store.h"

#include <optional>

#include <nlohmann/json.hpp>

#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "mesh/geometry.h"
#include "repro/cache.h"
#include "repro/descriptor_store.h"
#include "repro/geometry_cache.h"
#include "repro/record.h"
#include "repro/shard_policy.h"
#include "repro/stages.h"

namespace pr {
namespace {

constexpr int kPerturbedMeshStageVersion = 1;  // bump when src/perturb changes its output
constexpr std::size_t kPerturbedSpectraBytes = std::size_t{192}
                                               << 20;  // ~150 shapes of 3,400 vertices × 48 pairs

std::string perturbed_mesh_key(const ShapeGeometry& clean, const Perturbation& perturbation) {
  nlohmann::json config = {{"kind", to_string(perturbation.kind)},
                           {"severity", perturbation.severity},
                           {"seed", perturbation.seed}};
  if (!perturbation.rescale_to_unit_area) config["rescale"] = "none";  // absent by default: keys unchanged
  return cache_key(stages::kPerturbedMesh, kPerturbedMeshStageVersion, config, {clean.hash});
}

}  // namespace

PerturbedStore::PerturbedStore(Cache& cache, GeometryCache& geometry, const ShardPolicy& shards,
                               RunRecord* const& record)
    : cache_(cache),
      geometry_(geometry),
      shards_(shards),
      record_(record),
      spectra_(kPerturbedSpectraBytes, [](const Spectrum& s) {
        return sizeof(double) * static_cast<std::size_t>(s.vectors.size() + s.values.size());
      }) {}

std::vector<std::string> PerturbedStore::perturbed_descriptor_keys(const Manifest& dataset,
                                                                   const DescriptorSpec& spec,
                                                                   const Perturbation& perturbation) {
  std::vector<std::string> keys(dataset.shapes.size());
  parallel_for(keys.size(), [&](std::size_t i) {
    const ShapeGeometry& clean = geometry_.geometry(dataset, i);
    const std::string mesh = perturbation.severity == identity_severity(perturbation.kind)
                                 ? clean.hash
                                 : perturbed_mesh_key(clean, perturbation);
    keys[i] = raw_descriptor_key(mesh, spec);
  });
  return keys;
}

TriMesh PerturbedStore::perturbed_mesh(const Manifest& dataset, std::size_t index,
                                       const Perturbation& perturbation) {
  const ShapeGeometry& clean = geometry_.geometry(dataset, index);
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

std::vector<Mat> PerturbedStore::perturbed_local_descriptors(const Manifest& dataset,
                                                             const DescriptorSpec& spec,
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
    return raw_descriptor_key(mesh_hash(mesh), mesh.num_vertices(), spec);
  };
  auto extract = [&](std::size_t i) {
    TriMesh mesh = perturbed_mesh(dataset, i, perturbation);
    const std::string key = key_of(mesh);
    return cache_.matrix(descriptor_stage(spec.family()), key, [&] {
      const ShapeGeometry g = make_geometry(std::move(mesh));
      std::shared_ptr<const Spectrum> spectrum;
      if (spec.needs_spectrum())
        spectrum = spectra_.get(shape_spectrum_key(g, spec.spectrum(), spec.mass),
                                [&] { return compute_shape_spectrum(g, spec.spectrum(), spec.mass); });
      return compute_raw_descriptor(g, spectrum.get(), spec, nullptr);
    });
  };
  parallel_for(n, [&](std::size_t i) {
    if (shards_.owns(i)) locals[i] = extract(i);
    progress.tick();
  });
  if (shards_.sharded())
    shards_.fill_unowned(
        locals, [&](std::size_t i) { return geometry_.vertex_count(dataset, i); },
        [&](std::size_t i) {
          return cache_.load_matrix(descriptor_stage(spec.family()),
                                    key_of(perturbed_mesh(dataset, i, perturbation)));
        },
        extract);
  for (Mat& X : locals) X = normalize_shape_descriptor(X, spec.normalization, what);
  return locals;
}

}  // namespace pr
