#include "repro/methods.h"

#include <utility>
#include <variant>

#include "core/errors.h"
#include "repro/config.h"

namespace pr {
namespace {

MassType parse_mass(const ConfigNode& node) {
  const std::string mass = node.get_choice("mass", {"barycentric", "voronoi"}, "barycentric");
  return mass == "voronoi" ? MassType::voronoi : MassType::barycentric;
}

std::string mass_name(MassType mass) { return mass == MassType::voronoi ? "voronoi" : "barycentric"; }

NormalizationScope parse_normalization(const ConfigNode& node) {
  const std::string scope =
      node.get_choice("normalization", {"none", "per_shape", "dataset", "pca_whiten"}, "none");
  if (scope == "per_shape") return NormalizationScope::per_shape;
  if (scope == "dataset") return NormalizationScope::dataset;
  if (scope == "pca_whiten") return NormalizationScope::pca_whiten;
  return NormalizationScope::none;
}

}  // namespace

std::string to_string(NormalizationScope scope) {
  switch (scope) {
    case NormalizationScope::none:
      return "none";
    case NormalizationScope::per_shape:
      return "per_shape";
    case NormalizationScope::dataset:
      return "dataset";
    case NormalizationScope::pca_whiten:
      return "pca_whiten";
  }
  return "?";
}

namespace {

// kStageVersion of the alternative of DescriptorFamilyOptions whose kFamily is `family` (0: none).
template <std::size_t... I>
constexpr int stage_version_of(DescriptorFamily family, std::index_sequence<I...>) {
  int version = 0;
  ((std::variant_alternative_t<I, DescriptorFamilyOptions>::kFamily == family
        ? (version = std::variant_alternative_t<I, DescriptorFamilyOptions>::kStageVersion, true)
        : false) ||
   ...);
  return version;
}

}  // namespace

int descriptor_stage_version(DescriptorFamily family) {
  return stage_version_of(family, std::make_index_sequence<std::variant_size_v<DescriptorFamilyOptions>>{});
}

int DescriptorSpec::stage_version() const {
  return std::visit([](const auto& options) { return std::decay_t<decltype(options)>::kStageVersion; },
                    family_options);
}

DescriptorFamily DescriptorSpec::family() const {
  return std::visit([](const auto& options) { return std::decay_t<decltype(options)>::kFamily; },
                    family_options);
}

void DescriptorSpec::wrong_family(DescriptorFamily wanted) const {
  throw InvalidInputError("descriptor of family '" + family_name() + "' has no " + to_string(wanted) +
                          " options");
}

bool DescriptorSpec::needs_spectrum() const {
  return std::visit([](const auto& options) { return options.needs_spectrum(); }, family_options);
}

const SpectrumOptions& DescriptorSpec::spectrum() const {
  switch (family()) {
    case DescriptorFamily::dgm:
      return dgm().spectrum.options;
    case DescriptorFamily::hks:
      return hks().spectrum.options;
    case DescriptorFamily::wks:
      return wks().spectrum.options;
    case DescriptorFamily::sihks:
      return sihks().spectrum.options;
    case DescriptorFamily::gmsd:
      return gmsd().spectrum().options;
    default:
      throw InvalidInputError("descriptor family '" + family_name() + "' computes no spectrum");
  }
}

SpectrumSign DescriptorSpec::spectrum_sign() const {
  switch (family()) {
    case DescriptorFamily::hks:
      return hks().spectrum.sign;
    case DescriptorFamily::wks:
      return wks().spectrum.sign;
    case DescriptorFamily::sihks:
      return sihks().spectrum.sign;
    case DescriptorFamily::gmsd:
      return gmsd().spectrum().sign;
    default:
      return SpectrumSign::psd;
  }
}

DescriptorSpec parse_descriptor_spec(const ConfigNode& node) {
  DescriptorSpec spec;
  const std::string family = node.get_choice(
      "family", {"dgm", "hks", "wks", "sihks", "gmsd", "hks_cheb", "hks_pade", "hks_mr", "lift"}, "");
  if (family.empty())
    node.fail("missing key 'family' (one of dgm, hks, wks, sihks, gmsd, hks_cheb, hks_pade, hks_mr, lift)");
  spec.mass = parse_mass(node);
  spec.normalization = parse_normalization(node);
  node.allow({"name", "note"});
  if (family == "dgm")
    spec.family_options = DgmSpec::parse(node);
  else if (family == "hks")
    spec.family_options = HksSpec::parse(node);
  else if (family == "wks")
    spec.family_options = WksSpec::parse(node);
  else if (family == "sihks")
    spec.family_options = SihksSpec::parse(node);
  else if (family == "gmsd")
    spec.family_options = GmsdSpec::parse(node, spec.mass);
  else if (family == "hks_cheb")
    spec.family_options = HksChebyshevSpec::parse(node);
  else if (family == "hks_pade")
    spec.family_options = HksPadeSpec::parse(node);
  else if (family == "hks_mr")
    spec.family_options = HksMultiresolutionSpec::parse(node);
  else
    spec.family_options = LiftSpec::parse(node);
  node.reject_unknown();
  return spec;
}

nlohmann::json DescriptorSpec::raw_key_json() const {
  nlohmann::json j = std::visit(
      [&](const auto& options) {
        if constexpr (std::is_same_v<std::decay_t<decltype(options)>, GmsdSpec>)
          return options.to_json(mass);  // the signature's nested key carries the mass
        else
          return options.to_json();
      },
      family_options);
  j["family"] = family_name();
  j["mass"] = mass_name(mass);
  return j;
}

nlohmann::json DescriptorSpec::raw_key_json(Eigen::Index vertices) const {
  nlohmann::json j = raw_key_json();
  if (family() != DescriptorFamily::dgm) return j;
  const HeatResponseOptions& heat = dgm().heat;
  const FactorizationKind used = heat_factorization(heat, vertices);
  // Only where the size rule switches the kind, so every mesh below the threshold keeps its key.
  if (heat.system == HeatSystem::paper && used != heat.indefinite_factorization)
    j["heat"]["factorization"] = to_string(used);
  return j;
}

nlohmann::json DescriptorSpec::to_json() const {
  nlohmann::json j = raw_key_json();
  j["normalization"] = to_string(normalization);
  return j;
}

}  // namespace pr
