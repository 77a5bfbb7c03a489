#pragma once
// Descriptor methods as configured in YAML: one spec type for every local descriptor family, with
// all options resolved (defaults filled in) so the canonical JSON is a complete cache key.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.h"
#include "descriptors/dgm.h"
#include "descriptors/gmsd.h"
#include "descriptors/heat_approximation.h"
#include "descriptors/spectral.h"
#include "lift/lift.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"

namespace pr {

class ConfigNode;

enum class DescriptorFamily {
  dgm,
  hks,
  wks,
  sihks,
  gmsd,      // six GMSD moments over an HKS or WKS signature (gmsd_signature)
  hks_cheb,  // eigensolver-free heat-kernel diagonal approximations at `approx_times`
  hks_pade,
  hks_mr,
  lift,  // per-vertex features lifted from rendered views, or read from .npy files (src/lift)
};
std::string to_string(DescriptorFamily family);

enum class NormalizationScope {
  none,        // raw local descriptor
  per_shape,   // z-score statistics of the shape itself, then signed log
  dataset,     // z-score statistics pooled over the fitting shapes of the dataset, then signed log
  pca_whiten,  // DGM-Linear (tab:dgm-linear): PCA whitening fitted on the fitting shapes' raw channels
};
std::string to_string(NormalizationScope scope);

// The `lift` family (tab:foundation-probe): rendered normals lifted to the vertices here, or
// per-vertex features lifted elsewhere (DINOv2) and read from
// <dataset dir>/features/<feature_name>/<shape id>.npy (format: src/lift/npy.h).
enum class LiftSource { normals, file };
struct LiftSpec {
  LiftSource source = LiftSource::normals;
  LiftOptions view;          // cameras and resolution (normals only)
  std::string feature_name;  // file: the features/ subfolder, e.g. dinov2_small
  std::string provider;      // file: who makes them, for "not available: needs <provider> features"
};

struct DescriptorSpec {
  std::string family_name;  // "dgm", ...
  DescriptorFamily family = DescriptorFamily::dgm;
  MassType mass = MassType::barycentric;
  DgmOptions dgm;
  SpectrumOptions spectrum;
  HksOptions hks;
  WksOptions wks;
  SihksOptions sihks;
  GmsdOptions gmsd;
  DescriptorFamily gmsd_signature = DescriptorFamily::hks;  // hks or wks
  std::vector<double> approx_times;                         // hks_cheb / hks_pade / hks_mr target times
  HksChebyshevOptions cheb;
  HksPadeOptions pade;
  HksMultiresolutionOptions mr;
  LiftSpec lift;
  NormalizationScope normalization = NormalizationScope::none;
  // `spectrum.sign` (hks, wks, sihks, gmsd): which stiffness sign the eigensolver was handed
  // (descriptors/spectral.h SpectrumSign). The cached PSD spectrum is transformed, not recomputed.
  SpectrumSign spectrum_sign = SpectrumSign::psd;

  bool needs_spectrum() const {
    switch (family) {
      case DescriptorFamily::dgm:
        return dgm.scales_from_spectrum;
      case DescriptorFamily::hks_cheb:
      case DescriptorFamily::hks_pade:
      case DescriptorFamily::hks_mr:
        return false;  // the point of these baselines
      case DescriptorFamily::lift:
        return false;
      default:
        return true;
    }
  }
  // Everything that determines the raw local descriptor (not the normalisation), for cache keys.
  nlohmann::json raw_key_json() const;
  nlohmann::json to_json() const;  // raw_key_json + normalisation
};

// Parses a descriptor mapping (see experiments/descriptors.yaml); unknown keys are errors.
DescriptorSpec parse_descriptor_spec(const ConfigNode& node);

// Version of the raw-descriptor maths per family; bump when a formula changes so caches refresh.
int descriptor_stage_version(DescriptorFamily family);

}  // namespace pr
