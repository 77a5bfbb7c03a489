#pragma once
// Descriptor methods as configured in YAML: the fields every local descriptor has (mass,
// normalisation) and the family's own options (repro/descriptor_families.h), with all options
// resolved (defaults filled in) so the canonical JSON is a complete cache key.
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "repro/descriptor_families.h"

namespace pr {

enum class NormalizationScope {
  none,        // raw local descriptor
  per_shape,   // z-score statistics of the shape itself, then signed log
  dataset,     // z-score statistics pooled over the fitting shapes of the dataset, then signed log
  pca_whiten,  // DGM-Linear (tab:dgm-linear): PCA whitening fitted on the fitting shapes' raw channels
};
std::string to_string(NormalizationScope scope);

struct DescriptorSpec {
  MassType mass = MassType::barycentric;
  NormalizationScope normalization = NormalizationScope::none;
  DescriptorFamilyOptions family_options;  // the family is the alternative held (DGM by default)

  DescriptorFamily family() const;
  // The held family's kStageVersion: the version of its raw descriptor in the cache keys.
  int stage_version() const;
  std::string family_name() const { return to_string(family()); }  // "dgm", ...
  // The family's options; InvalidInputError naming both families when the spec is another family.
  DgmSpec& dgm() { return options_of<DgmSpec>(); }
  const DgmSpec& dgm() const { return options_of<DgmSpec>(); }
  const HksSpec& hks() const { return options_of<HksSpec>(); }
  const WksSpec& wks() const { return options_of<WksSpec>(); }
  const SihksSpec& sihks() const { return options_of<SihksSpec>(); }
  const GmsdSpec& gmsd() const { return options_of<GmsdSpec>(); }
  const HksChebyshevSpec& hks_chebyshev() const { return options_of<HksChebyshevSpec>(); }
  const HksPadeSpec& hks_pade() const { return options_of<HksPadeSpec>(); }
  const HksMultiresolutionSpec& hks_multiresolution() const { return options_of<HksMultiresolutionSpec>(); }
  const LiftSpec& lift() const { return options_of<LiftSpec>(); }

  bool needs_spectrum() const;
  // The eigen-solve (needs_spectrum() families and DGM); InvalidInputError for the others.
  const SpectrumOptions& spectrum() const;
  SpectrumSign spectrum_sign() const;  // psd where the family has no sign
  // Everything that determines the raw local descriptor (not the normalisation), for cache keys:
  // {family, mass} and the family's to_json().
  nlohmann::json raw_key_json() const;
  // The key of this spec's descriptor of a mesh with `vertices` vertices: raw_key_json(), with the
  // factorisation the DGM size rule (heat.mumps_min_vertices) picks for that mesh where it switches
  // the spec's kind. Equal to raw_key_json() below the threshold.
  nlohmann::json raw_key_json(Eigen::Index vertices) const;
  nlohmann::json to_json() const;  // raw_key_json + normalisation
  bool operator==(const DescriptorSpec&) const = default;

 private:
  template <class Family>
  Family& options_of() {
    if (auto* options = std::get_if<Family>(&family_options)) return *options;
    wrong_family(Family::kFamily);
  }
  template <class Family>
  const Family& options_of() const {
    if (const auto* options = std::get_if<Family>(&family_options)) return *options;
    wrong_family(Family::kFamily);
  }
  [[noreturn]] void wrong_family(DescriptorFamily wanted) const;
};

// Parses a descriptor mapping (see experiments/descriptors.yaml); unknown keys are errors.
DescriptorSpec parse_descriptor_spec(const ConfigNode& node);

// Version of the raw-descriptor maths per family: the kStageVersion of the family's spec struct
// (descriptor_families.h), which is where it is bumped when a formula changes so caches refresh.
int descriptor_stage_version(DescriptorFamily family);

}  // namespace pr
