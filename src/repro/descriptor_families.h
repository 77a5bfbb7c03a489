#pragma once
// The options of each local-descriptor family as configured in YAML (experiments/descriptors.yaml):
// one struct per family, its parser and its cache-key JSON side by side. `to_json()` writes every
// field `parse()` reads that can change the descriptor, in the spelling `parse()` also accepts, so
// the cache key is made by the code that parses (tests/methods_test.cpp checks
// parse(to_json(s)) == s per family). Adding a family: docs/design.md#descriptor-families.
#include <string>
#include <variant>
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
  gmsd,      // six GMSD moments over an HKS or WKS signature
  hks_cheb,  // eigensolver-free heat-kernel diagonal approximations at `times`
  hks_pade,
  hks_mr,
  lift,  // per-vertex features lifted from rendered views, or read from .npy files (src/lift)
};
std::string to_string(DescriptorFamily family);

// The eigen-solve a spectral family reads: the solver's options and which stiffness sign the
// eigensolver was handed (descriptors/spectral.h SpectrumSign; the cached PSD spectrum is
// transformed, not recomputed).
struct SpectrumSpec {
  SpectrumOptions options;
  SpectrumSign sign = SpectrumSign::psd;
  // Reads node["spectrum"] when present; `sign` only where the family supports one (not DGM).
  static SpectrumSpec parse(const ConfigNode& node, bool with_sign);
  nlohmann::json to_json() const;  // {count, shift, tolerance}, plus sign when not psd
  bool operator==(const SpectrumSpec&) const = default;
};

// ------------------------------------------------------------------------------------------ dgm
struct DgmSpec : DgmOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::dgm;
  static constexpr int kStageVersion = 1;
  SpectrumSpec spectrum;  // scales_from_spectrum only; the PSD eigenvalues (no sign)
  static DgmSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return scales_from_spectrum; }
  bool operator==(const DgmSpec&) const = default;
};

// ------------------------------------------------------------------------------- hks, wks, sihks
struct HksSpec : HksOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::hks;
  static constexpr int kStageVersion = 1;
  SpectrumSpec spectrum;
  static HksSpec parse(const ConfigNode& node);             // the options and node["spectrum"]
  static HksOptions parse_options(const ConfigNode& node);  // the options only (GMSD's signature)
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return true; }
  bool operator==(const HksSpec&) const = default;
};

struct WksSpec : WksOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::wks;
  static constexpr int kStageVersion = 1;
  SpectrumSpec spectrum;
  static WksSpec parse(const ConfigNode& node);
  static WksOptions parse_options(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return true; }
  bool operator==(const WksSpec&) const = default;
};

struct SihksSpec : SihksOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::sihks;
  static constexpr int kStageVersion = 2;  // 2: negligible heat weights dropped (last-bit changes)
  SpectrumSpec spectrum;
  static SihksSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return true; }
  bool operator==(const SihksSpec&) const = default;
};

// ----------------------------------------------------------------------------------------- gmsd
// GMSD moments over an HKS or WKS signature. YAML: `signature: hks|wks`, the signature's options in
// `signature_options` and its eigen-solve in `spectrum`; the key nests the signature's own key
// (with the descriptor's mass), which `parse` also reads as `signature: {family: hks, ...}`.
struct GmsdSpec {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::gmsd;
  static constexpr int kStageVersion = 1;
  std::variant<HksSpec, WksSpec> signature;
  bool log_signature = true;
  GmsdRingWeighting ring_weighting = GmsdRingWeighting::uniform;
  bool include_center = true;
  static GmsdSpec parse(const ConfigNode& node, MassType mass);
  nlohmann::json to_json(MassType mass) const;
  DescriptorFamily signature_family() const;  // hks or wks
  const SpectrumSpec& spectrum() const;       // the signature's
  GmsdOptions options() const;                // for gmsd() (uniform weights in log scale)
  bool needs_spectrum() const { return true; }
  bool operator==(const GmsdSpec&) const = default;
};

// ------------------------------------------------------------ hks_cheb, hks_pade, hks_mr (no eigensolve)
struct HksChebyshevSpec : HksChebyshevOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::hks_cheb;
  static constexpr int kStageVersion = 1;
  std::vector<double> times;  // target diffusion times
  static HksChebyshevSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return false; }  // the point of these baselines
  bool operator==(const HksChebyshevSpec&) const = default;
};

struct HksPadeSpec : HksPadeOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::hks_pade;
  static constexpr int kStageVersion = 1;
  std::vector<double> times;
  static HksPadeSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return false; }
  bool operator==(const HksPadeSpec&) const = default;
};

struct HksMultiresolutionSpec : HksMultiresolutionOptions {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::hks_mr;
  static constexpr int kStageVersion = 2;  // 2: negligible heat weights dropped (last-bit changes)
  std::vector<double> times;
  static HksMultiresolutionSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return false; }
  bool operator==(const HksMultiresolutionSpec&) const = default;
};

// ----------------------------------------------------------------------------------------- lift
// tab:foundation-probe: rendered normals lifted to the vertices here, or per-vertex features lifted
// elsewhere (DINOv2) and read from <dataset dir>/features/<feature_name>/<shape id>.npy
// (format: src/lift/npy.h).
enum class LiftSource { normals, file };
struct LiftSpec {
  static constexpr DescriptorFamily kFamily = DescriptorFamily::lift;
  static constexpr int kStageVersion = 1;
  LiftSource source = LiftSource::normals;
  LiftOptions view;          // cameras and resolution (normals only)
  std::string feature_name;  // file: the features/ subfolder, e.g. dinov2_small
  // file: who makes them, for "not available: needs <provider> features". A label: not in the key
  // (the only field to_json leaves out whatever its value).
  std::string provider;
  static LiftSpec parse(const ConfigNode& node);
  nlohmann::json to_json() const;
  bool needs_spectrum() const { return false; }
  bool operator==(const LiftSpec&) const = default;
};

// The family-specific part of a DescriptorSpec: which alternative is held is the family. Each
// alternative names its family (kFamily) and the version of its raw-descriptor maths in the cache
// keys (kStageVersion: bump it when the family's computation changes its output, so caches refresh).
using DescriptorFamilyOptions = std::variant<DgmSpec, HksSpec, WksSpec, SihksSpec, GmsdSpec, HksChebyshevSpec,
                                             HksPadeSpec, HksMultiresolutionSpec, LiftSpec>;

}  // namespace pr
