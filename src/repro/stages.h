#pragma once
// Cache stage names: the first field of every cache key and the folder of its entries
// (<cache>/entries/<stage>/). Renaming one orphans every cached entry of that stage, so these
// strings never change; a new stage gets a new name here.
#include <string>

#include "repro/methods.h"

namespace pr {

namespace stages {

// Shape-level stages: computed per mesh, kept when a sharded run writes the cache.
inline constexpr char kSpectrum[] = "spectrum";        // Laplacian eigenpairs of a shape
inline constexpr char kEigenvalues[] = "eigenvalues";  // their eigenvalues alone
inline constexpr char kDgmDetails[] = "dgm_details";   // seeds, scales and raw statistics of a DGM descriptor
inline constexpr char kPerturbedMesh[] = "perturbed-mesh";
inline constexpr char kDescriptorPrefix[] = "descriptor-";  // + family: local descriptors (descriptor_stage)
inline constexpr char kLiftDescriptor[] = "descriptor-lift";  // lifted view features, keyed by the whole set
inline constexpr char kDgmExplicitSeeds[] = "descriptor-dgm-explicit-seeds";  // DGM on given seeds

// Dataset-level stages: fitted or evaluated over a set of shapes.
inline constexpr char kExtractionTiming[] = "extraction-timing";
inline constexpr char kLocalDescriptor[] = "local-descriptor";  // key of a normalised local descriptor
inline constexpr char kCodebook[] = "codebook";
inline constexpr char kPcaBasis[] = "pca-basis";
inline constexpr char kRetrieval[] = "retrieval";
inline constexpr char kRobustnessDrop[] = "robustness-drop";
inline constexpr char kCsas[] = "csas";
inline constexpr char kSideClassifier[] = "side-classifier";
inline constexpr char kMapEvaluation[] = "map-evaluation";
inline constexpr char kNnMapEvaluation[] = "nn-map-evaluation";
inline constexpr char kFunctionalMap[] = "functional-map";
inline constexpr char kPermutationCheck[] = "permutation-check";
inline constexpr char kCompressionSamples[] = "compression-samples";
inline constexpr char kCompressibility[] = "compressibility";
inline constexpr char kTotalPersistence[] = "total-persistence";
inline constexpr char kProbeDecimatedMesh[] =
    "probe-decimated-mesh";  // tab:mechanism-probes' decimated meshes

}  // namespace stages

// "descriptor-dgm", "descriptor-hks", ...: the stage of a family's per-shape local descriptors.
inline std::string descriptor_stage(DescriptorFamily family) {
  return stages::kDescriptorPrefix + to_string(family);
}

// Whether a stage holds per-shape descriptors of some family (descriptor_stage or kLiftDescriptor).
inline bool is_descriptor_stage(const std::string& stage) {
  return stage.rfind(stages::kDescriptorPrefix, 0) == 0;
}

}  // namespace pr
