#include "repro/methods.h"

#include <cmath>

#include "core/errors.h"
#include "repro/config.h"

namespace pr {
namespace {

MassType parse_mass(const ConfigNode& node) {
  const std::string mass = node.get_choice("mass", {"barycentric", "voronoi"}, "barycentric");
  return mass == "voronoi" ? MassType::voronoi : MassType::barycentric;
}

std::string mass_name(MassType mass) { return mass == MassType::voronoi ? "voronoi" : "barycentric"; }

void parse_spectrum(const ConfigNode& node, SpectrumOptions& spectrum, SpectrumSign* sign = nullptr) {
  if (!node.has("spectrum")) return;
  const ConfigNode s = node["spectrum"];
  spectrum.count = static_cast<int>(s.get_int("count", spectrum.count));
  spectrum.shift = s.get_double("shift", spectrum.shift);
  spectrum.tolerance = s.get_double("tolerance", spectrum.tolerance);
  if (sign)
    *sign = spectrum_sign_from_string(
        s.get_choice("sign", {"psd", "libigl_pyfm", "libigl_signed"}, to_string(*sign)));
  if (spectrum.count < 2) s.fail("count must be at least 2");
  if (spectrum.shift >= 0) s.fail("shift must be negative so that L - shift*M is positive definite");
  s.reject_unknown();
}

NormalizationScope parse_normalization(const ConfigNode& node) {
  const std::string scope =
      node.get_choice("normalization", {"none", "per_shape", "dataset", "pca_whiten"}, "none");
  if (scope == "per_shape") return NormalizationScope::per_shape;
  if (scope == "dataset") return NormalizationScope::dataset;
  if (scope == "pca_whiten") return NormalizationScope::pca_whiten;
  return NormalizationScope::none;
}

nlohmann::json spectrum_json(const SpectrumOptions& s, SpectrumSign sign = SpectrumSign::psd) {
  nlohmann::json j = {{"count", s.count}, {"shift", s.shift}, {"tolerance", s.tolerance}};
  if (sign != SpectrumSign::psd)
    j["sign"] = to_string(sign);  // absent by default: older cache keys stay valid
  return j;
}

std::string hks_grid_name(HksTimeGrid grid) {
  switch (grid) {
    case HksTimeGrid::pyfm:
      return "pyfm";
    case HksTimeGrid::fixed:
      return "fixed";
    case HksTimeGrid::sun:
      return "sun";
  }
  return "?";
}

}  // namespace

std::string to_string(DescriptorFamily family) {
  switch (family) {
    case DescriptorFamily::dgm:
      return "dgm";
    case DescriptorFamily::hks:
      return "hks";
    case DescriptorFamily::wks:
      return "wks";
    case DescriptorFamily::sihks:
      return "sihks";
    case DescriptorFamily::gmsd:
      return "gmsd";
    case DescriptorFamily::hks_cheb:
      return "hks_cheb";
    case DescriptorFamily::hks_pade:
      return "hks_pade";
    case DescriptorFamily::hks_mr:
      return "hks_mr";
    case DescriptorFamily::lift:
      return "lift";
  }
  return "?";
}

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

int descriptor_stage_version(DescriptorFamily family) {
  switch (family) {
    case DescriptorFamily::dgm:
      return 1;
    case DescriptorFamily::hks:
      return 1;
    case DescriptorFamily::wks:
      return 1;
    case DescriptorFamily::sihks:
      return 1;
    case DescriptorFamily::gmsd:
      return 1;
    case DescriptorFamily::hks_cheb:
      return 1;
    case DescriptorFamily::hks_pade:
      return 1;
    case DescriptorFamily::hks_mr:
      return 1;
    case DescriptorFamily::lift:
      return 1;
  }
  return 0;
}

DescriptorSpec parse_descriptor_spec(const ConfigNode& node) {
  DescriptorSpec spec;
  spec.family_name = node.get_choice(
      "family", {"dgm", "hks", "wks", "sihks", "gmsd", "hks_cheb", "hks_pade", "hks_mr", "lift"}, "");
  if (spec.family_name.empty())
    node.fail("missing key 'family' (one of dgm, hks, wks, sihks, gmsd, hks_cheb, hks_pade, hks_mr, lift)");
  spec.mass = parse_mass(node);
  spec.normalization = parse_normalization(node);
  node.allow({"name", "note"});
  if (spec.family_name == "dgm") {
    spec.family = DescriptorFamily::dgm;
    DgmOptions& o = spec.dgm;
    if (node.has("seeds")) {
      const ConfigNode s = node["seeds"];
      o.seed_count = static_cast<int>(s.get_int("count", o.seed_count));
      o.seed_mode = seed_mode_from_string(
          s.get_choice("mode", {"euclidean_deterministic", "geodesic_deterministic", "euclidean_random"},
                       to_string(o.seed_mode)));
      o.random_seed =
          static_cast<std::uint64_t>(s.get_int("random_seed", static_cast<std::int64_t>(o.random_seed)));
      if (o.seed_count < 1) s.fail("count must be positive");
      s.reject_unknown();
    }
    if (node.has("heat")) {
      const ConfigNode h = node["heat"];
      if (h.has("scales")) o.heat.scales = h["scales"].as_doubles();
      o.heat.epsilon = h.get_double("epsilon", o.heat.epsilon);
      o.heat.system =
          heat_system_from_string(h.get_choice("system", {"as_written", "paper"}, to_string(o.heat.system)));
      o.heat.steps = static_cast<int>(h.get_int("steps", o.heat.steps));
      // Multistep: each of the `steps` solves at the full t (one factorisation per scale; the
      // diffusion time grows to steps·t) or at t/steps (total time t, as a time-split scheme would).
      o.split_step_time =
          h.get_choice("step_time", {"full", "split"}, o.split_step_time ? "split" : "full") == "split";
      if (h.has("spd_factorization"))
        o.heat.spd_factorization = factorization_from_string(h["spd_factorization"].as_string());
      if (h.has("indefinite_factorization"))
        o.heat.indefinite_factorization =
            factorization_from_string(h["indefinite_factorization"].as_string());
      // The LDLᵀ/LLᵀ check's thresholds (HeatResponseOptions): above them a scale is solved by LU.
      o.heat.pivot_tolerance = h.get_double("pivot_tolerance", o.heat.pivot_tolerance);
      o.heat.backward_error_tolerance =
          h.get_double("backward_error_tolerance", o.heat.backward_error_tolerance);
      if (!(o.heat.pivot_tolerance >= 0)) h.fail("pivot_tolerance must be >= 0");
      if (!(o.heat.backward_error_tolerance > 0)) h.fail("backward_error_tolerance must be positive");
      if (o.heat.scales.empty()) h.fail("scales must not be empty");
      for (double t : o.heat.scales)
        if (!(t > 0)) h.fail("scales must be positive");
      if (o.heat.steps < 1) h.fail("steps must be at least 1");
      h.reject_unknown();
    }
    o.field = dgm_field_from_string(node.get_choice(
        "field", {"implicit_heat", "graph_geodesic", "heat_method_geodesic"}, to_string(o.field)));
    if (node.has("heat_method_mode"))
      o.heat_method_mode = heat_method_mode_from_string(node["heat_method_mode"].as_string());
    o.scales_from_spectrum = node.get_bool("scales_from_spectrum", o.scales_from_spectrum);
    o.tensor_branch = node.get_bool("tensor_branch", o.tensor_branch);
    o.tensor_temperature = node.get_double("tensor_temperature", o.tensor_temperature);
    if (node.has(
            "noise")) {  // probes: Gaussian noise before the Eq. 2 / log transform (DgmOptions::noise_sigma)
      const ConfigNode n = node["noise"];
      o.noise_sigma = n.get_double("sigma", o.noise_sigma);
      o.noise_seed = static_cast<std::uint64_t>(n.get_int("seed", static_cast<std::int64_t>(o.noise_seed)));
      if (!(o.noise_sigma >= 0)) n.fail("sigma must be >= 0");
      n.reject_unknown();
    }
    if (o.scales_from_spectrum) parse_spectrum(node, spec.spectrum);
    if (node.has("moments")) {
      o.moments.clear();
      for (const std::string& m : node["moments"].as_strings()) o.moments.push_back(moment_from_string(m));
      if (o.moments.empty()) node.fail("moments must not be empty");
    }
  } else if (spec.family_name == "lift") {
    // tab:foundation-probe: `features: normals` renders and lifts here; `features: file` reads
    // <dataset dir>/features/<feature_name>/<shape id>.npy (src/lift/npy.h).
    spec.family = DescriptorFamily::lift;
    LiftSpec& l = spec.lift;
    l.source = node.get_choice("features", {"normals", "file"}, "normals") == "file" ? LiftSource::file
                                                                                     : LiftSource::normals;
    if (l.source == LiftSource::normals) {
      l.view.views = static_cast<int>(node.get_int("views", l.view.views));
      l.view.resolution = static_cast<int>(node.get_int("resolution", l.view.resolution));
      l.view.elevation_degrees = node.get_double("elevation_degrees", l.view.elevation_degrees);
      l.view.margin = node.get_double("margin", l.view.margin);
      if (l.view.views < 1) node.fail("views must be at least 1");
      if (l.view.resolution < 8 || l.view.resolution > 4096) node.fail("resolution must be in 8..4096");
      if (!(std::abs(l.view.elevation_degrees) < 90)) node.fail("elevation_degrees must be in (-90, 90)");
      if (!(l.view.margin >= 1)) node.fail("margin must be >= 1 (the whole mesh in every view)");
    } else {
      l.feature_name = node.get_string("feature_name", "");
      if (l.feature_name.empty() || l.feature_name.find('/') != std::string::npos || l.feature_name == "..")
        node.fail("feature_name must name one folder under <dataset dir>/features/, e.g. dinov2_small");
      l.provider = node.get_string("provider", l.feature_name);
    }
  } else if (spec.family_name == "hks_cheb" || spec.family_name == "hks_pade" ||
             spec.family_name == "hks_mr") {
    spec.family = spec.family_name == "hks_cheb"   ? DescriptorFamily::hks_cheb
                  : spec.family_name == "hks_pade" ? DescriptorFamily::hks_pade
                                                   : DescriptorFamily::hks_mr;
    spec.approx_times = node["times"].as_doubles();
    if (spec.approx_times.empty()) node.fail("times must not be empty");
    for (double t : spec.approx_times)
      if (!(t > 0)) node.fail("times must be positive");
    spec.cheb.degree = static_cast<int>(node.get_int("degree", spec.cheb.degree));
    const int probes = static_cast<int>(node.get_int("probes", spec.cheb.probes));
    spec.cheb.probes = spec.pade.probes = probes;
    const auto seed =
        static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(spec.cheb.seed)));
    spec.cheb.seed = spec.pade.seed = seed;
    spec.pade.steps = static_cast<int>(node.get_int("steps", spec.pade.steps));
    spec.mr.landmarks = static_cast<int>(node.get_int("landmarks", spec.mr.landmarks));
  } else {
    parse_spectrum(node, spec.spectrum, &spec.spectrum_sign);
    if (spec.family_name == "gmsd") {
      spec.family = DescriptorFamily::gmsd;
      const std::string signature = node.get_choice("signature", {"hks", "wks"}, "hks");
      spec.gmsd_signature = signature == "hks" ? DescriptorFamily::hks : DescriptorFamily::wks;
      // The signature's own options, as in descriptors.yaml's hks / wks entries.
      if (node.has("signature_options")) {
        nlohmann::json inner = node["signature_options"].to_json();
        inner["family"] = signature;
        const DescriptorSpec base = parse_descriptor_spec(
            ConfigNode::parse(inner.dump(), node.source() + ": " + node.path() + ".signature_options"));
        spec.hks = base.hks;
        spec.wks = base.wks;
      }
      GmsdOptions& g = spec.gmsd;
      g.log_signature = node.get_bool("log_signature", g.log_signature);
      g.uniform_in_log_scale = node.get_bool("uniform_in_log_scale", true);
      if (!g.uniform_in_log_scale)
        node.fail("uniform_in_log_scale: false needs the time values; not supported from YAML");
      g.ring_weighting = node.get_choice("ring_weighting", {"uniform", "area"}, "uniform") == "area"
                             ? GmsdRingWeighting::area
                             : GmsdRingWeighting::uniform;
      g.include_center = node.get_bool("include_center", g.include_center);
    } else if (spec.family_name == "hks") {
      spec.family = DescriptorFamily::hks;
      HksOptions& o = spec.hks;
      o.num_times = static_cast<int>(node.get_int("count", o.num_times));
      const std::string grid = node.get_choice("grid", {"pyfm", "fixed", "sun"}, hks_grid_name(o.grid));
      o.grid = grid == "pyfm" ? HksTimeGrid::pyfm : grid == "sun" ? HksTimeGrid::sun : HksTimeGrid::fixed;
      o.keep_zero_mode = node.get_bool("keep_zero_mode", o.keep_zero_mode);
      o.scaled = node.get_bool("scaled", o.scaled);
      o.fixed_t0 = node.get_double("fixed_t0", o.fixed_t0);
      o.fixed_base = node.get_double("fixed_base", o.fixed_base);
    } else if (spec.family_name == "wks") {
      spec.family = DescriptorFamily::wks;
      WksOptions& o = spec.wks;
      o.num_energies = static_cast<int>(node.get_int("count", o.num_energies));
      o.grid = node.get_choice("grid", {"pyfm", "aubry"}, o.grid == WksEnergyGrid::pyfm ? "pyfm" : "aubry") ==
                       "pyfm"
                   ? WksEnergyGrid::pyfm
                   : WksEnergyGrid::aubry;
      o.variance_factor = node.get_double("variance_factor", o.variance_factor);
      o.zero_cutoff = node.get_double("zero_cutoff", o.zero_cutoff);
      o.scaled = node.get_bool("scaled", o.scaled);
    } else {
      spec.family = DescriptorFamily::sihks;
      SihksOptions& o = spec.sihks;
      o.alpha = node.get_double("alpha", o.alpha);
      o.t0 = node.get_double("t0", o.t0);
      o.tau_min = node.get_double("tau_min", o.tau_min);
      o.tau_max = node.get_double("tau_max", o.tau_max);
      o.tau_step = node.get_double("tau_step", o.tau_step);
      o.num_frequencies = static_cast<int>(node.get_int("count", o.num_frequencies));
      o.drop_dc = node.get_bool("drop_dc", o.drop_dc);
      o.keep_zero_mode = node.get_bool("keep_zero_mode", o.keep_zero_mode);
      const std::string derivative = node.get_choice(
          "derivative", {"analytic", "finite_difference", "second_difference"}, to_string(o.derivative));
      o.derivative = derivative == "analytic"            ? SihksDerivative::analytic
                     : derivative == "finite_difference" ? SihksDerivative::finite_difference
                                                         : SihksDerivative::second_difference;
      if (!(o.tau_max > o.tau_min) || !(o.tau_step > 0)) node.fail("need tau_max > tau_min and tau_step > 0");
    }
  }
  node.reject_unknown();
  return spec;
}

nlohmann::json DescriptorSpec::raw_key_json() const {
  nlohmann::json j = {{"family", family_name}, {"mass", mass_name(mass)}};
  switch (family) {
    case DescriptorFamily::dgm: {
      const DgmOptions& o = dgm;
      std::vector<std::string> moments;
      for (Moment m : o.moments) moments.push_back(to_string(m));
      j["seeds"] = {
          {"count", o.seed_count}, {"mode", to_string(o.seed_mode)}, {"random_seed", o.random_seed}};
      j["heat"] = {{"scales", o.heat.scales},
                   {"epsilon", o.heat.epsilon},
                   {"system", to_string(o.heat.system)},
                   {"steps", o.heat.steps}};
      if (o.split_step_time && o.heat.steps > 1)
        j["heat"]["step_time"] = "split";  // one step: the same solve
      // The factorisation changes round-off only; it is recorded but part of the key for honesty.
      j["heat"]["factorization"] = o.heat.system == HeatSystem::as_written
                                       ? to_string(o.heat.spd_factorization)
                                       : to_string(o.heat.indefinite_factorization);
      // The check's thresholds decide which factorisation a scale used; keyed only when not the
      // defaults, so the default keys do not change.
      const HeatResponseOptions defaults;
      if (o.heat.pivot_tolerance != defaults.pivot_tolerance ||
          o.heat.backward_error_tolerance != defaults.backward_error_tolerance)
        j["heat"]["check"] = {{"pivot_tolerance", o.heat.pivot_tolerance},
                              {"backward_error_tolerance", o.heat.backward_error_tolerance}};
      j["moments"] = moments;
      j["field"] = to_string(o.field);
      if (o.field == DgmField::heat_method_geodesic) j["heat_method_mode"] = to_string(o.heat_method_mode);
      if (o.scales_from_spectrum) {
        j["scales_from_spectrum"] = true;
        j["spectrum"] = spectrum_json(spectrum);
      }
      if (o.tensor_branch) j["tensor"] = {{"temperature", o.tensor_temperature}};
      if (o.noise_sigma > 0) j["noise"] = {{"sigma", o.noise_sigma}, {"seed", o.noise_seed}};
      break;
    }
    case DescriptorFamily::hks:
      j["spectrum"] = spectrum_json(spectrum, spectrum_sign);
      j["count"] = hks.num_times;
      j["grid"] = hks_grid_name(hks.grid);
      j["keep_zero_mode"] = hks.keep_zero_mode;
      j["scaled"] = hks.scaled;
      if (hks.grid == HksTimeGrid::fixed) j["fixed"] = {hks.fixed_t0, hks.fixed_base};
      break;
    case DescriptorFamily::wks:
      j["spectrum"] = spectrum_json(spectrum, spectrum_sign);
      j["count"] = wks.num_energies;
      j["grid"] = wks.grid == WksEnergyGrid::pyfm ? "pyfm" : "aubry";
      j["variance_factor"] = wks.variance_factor;
      j["zero_cutoff"] = wks.zero_cutoff;
      j["scaled"] = wks.scaled;
      break;
    case DescriptorFamily::sihks:
      j["spectrum"] = spectrum_json(spectrum, spectrum_sign);
      j["alpha"] = sihks.alpha;
      j["t0"] = sihks.t0;
      j["tau"] = {sihks.tau_min, sihks.tau_max, sihks.tau_step};
      j["count"] = sihks.num_frequencies;
      j["drop_dc"] = sihks.drop_dc;
      j["keep_zero_mode"] = sihks.keep_zero_mode;
      if (sihks.derivative != SihksDerivative::analytic) j["derivative"] = to_string(sihks.derivative);
      break;
    case DescriptorFamily::gmsd: {
      DescriptorSpec base = *this;
      base.family = gmsd_signature;
      base.family_name = to_string(gmsd_signature);
      j["signature"] = base.raw_key_json();
      j["log_signature"] = gmsd.log_signature;
      j["ring_weighting"] = gmsd.ring_weighting == GmsdRingWeighting::area ? "area" : "uniform";
      j["include_center"] = gmsd.include_center;
      break;
    }
    case DescriptorFamily::hks_cheb:
      j["times"] = approx_times;
      j["degree"] = cheb.degree;
      j["probes"] = cheb.probes;
      j["seed"] = cheb.seed;
      break;
    case DescriptorFamily::hks_pade:
      j["times"] = approx_times;
      j["steps"] = pade.steps;
      j["probes"] = pade.probes;
      j["seed"] = pade.seed;
      break;
    case DescriptorFamily::hks_mr:
      j["times"] = approx_times;
      j["landmarks"] = mr.landmarks;
      break;
    case DescriptorFamily::lift:
      if (lift.source == LiftSource::normals) {
        j["features"] = "normals";
        j["views"] = lift.view.views;
        j["resolution"] = lift.view.resolution;
        j["elevation_degrees"] = lift.view.elevation_degrees;
        j["margin"] = lift.view.margin;
      } else {
        // The file's content hash joins the key in Workspace::descriptor_key (not known here).
        j["features"] = "file";
        j["feature_name"] = lift.feature_name;
      }
      break;
  }
  return j;
}

nlohmann::json DescriptorSpec::to_json() const {
  nlohmann::json j = raw_key_json();
  j["normalization"] = to_string(normalization);
  return j;
}

}  // namespace pr
