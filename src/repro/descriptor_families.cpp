#include "repro/descriptor_families.h"

#include <cmath>
#include <limits>

#include "repro/config.h"

namespace pr {
namespace {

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

std::string mass_name(MassType mass) { return mass == MassType::voronoi ? "voronoi" : "barycentric"; }

// `times` of the heat-approximation baselines: non-empty and positive.
std::vector<double> parse_times(const ConfigNode& node) {
  std::vector<double> times = node["times"].as_doubles();
  if (times.empty()) node.fail("times must not be empty");
  for (double t : times)
    if (!(t > 0)) node.fail("times must be positive");
  return times;
}

// A list of exactly `count` numbers (the key's spelling of grouped options, e.g. `fixed: [t0, base]`).
std::vector<double> parse_tuple(const ConfigNode& node, std::size_t count, const std::string& what) {
  std::vector<double> values = node.as_doubles();
  if (values.size() != count) node.fail("expected " + what);
  return values;
}

// One option in two spellings (YAML's flat keys, the key's grouped one): at most one may be given.
void reject_both(const ConfigNode& node, const std::string& grouped, const std::vector<std::string>& flat) {
  for (const std::string& key : flat)
    if (node.has(key)) node.fail("give '" + grouped + "' or '" + key + "', not both");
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

// ------------------------------------------------------------------------------------ spectrum

SpectrumSpec SpectrumSpec::parse(const ConfigNode& node, bool with_sign) {
  SpectrumSpec spec;
  if (!node.has("spectrum")) return spec;
  SpectrumOptions& spectrum = spec.options;
  const ConfigNode s = node["spectrum"];
  spectrum.count = static_cast<int>(s.get_int("count", spectrum.count));
  spectrum.shift = s.get_double("shift", spectrum.shift);
  spectrum.tolerance = s.get_double("tolerance", spectrum.tolerance);
  if (with_sign)
    spec.sign = spectrum_sign_from_string(
        s.get_choice("sign", {"psd", "libigl_pyfm", "libigl_signed"}, to_string(spec.sign)));
  if (spectrum.count < 2) s.fail("count must be at least 2");
  if (spectrum.shift >= 0) s.fail("shift must be negative so that L - shift*M is positive definite");
  s.reject_unknown();
  return spec;
}

nlohmann::json SpectrumSpec::to_json() const {
  nlohmann::json j = {{"count", options.count}, {"shift", options.shift}, {"tolerance", options.tolerance}};
  if (sign != SpectrumSign::psd)
    j["sign"] = to_string(sign);  // absent by default: older cache keys stay valid
  return j;
}

// ------------------------------------------------------------------------------------------ dgm

DgmSpec DgmSpec::parse(const ConfigNode& node) {
  DgmSpec o;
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
      o.heat.indefinite_factorization = factorization_from_string(h["indefinite_factorization"].as_string());
    // The key's spelling: the factorisation of the configured system.
    if (h.has("factorization")) {
      const bool spd = o.heat.system == HeatSystem::as_written;
      reject_both(h, "factorization", {spd ? "spd_factorization" : "indefinite_factorization"});
      (spd ? o.heat.spd_factorization : o.heat.indefinite_factorization) =
          factorization_from_string(h["factorization"].as_string());
    }
    // The size rule switches cholmod_ldlt to mumps_ldlt on meshes of at least mumps_min_vertices
    // vertices; `none` keeps cholmod_ldlt at every size. Any other indefinite kind is used at every
    // size, so a vertex count beside it contradicts it (the fix is named in the error).
    if (h.has("mumps_min_vertices")) {
      const ConfigNode m = h["mumps_min_vertices"];
      if (m.is_scalar() && m.as_string() == "none") {
        o.heat.mumps_min_vertices = 0;
      } else {
        const std::int64_t vertices = m.as_int();
        if (vertices < 1 || vertices > std::numeric_limits<int>::max())
          m.fail("must be a positive vertex count or none, not " + std::to_string(vertices));
        if (o.heat.indefinite_factorization != FactorizationKind::cholmod_ldlt)
          m.fail("switches cholmod_ldlt to mumps_ldlt by mesh size, but indefinite_factorization is " +
                 to_string(o.heat.indefinite_factorization) + "; set mumps_min_vertices: none to use " +
                 to_string(o.heat.indefinite_factorization) + " at every size");
        o.heat.mumps_min_vertices = static_cast<int>(vertices);
      }
    }
    if (o.heat.indefinite_factorization != FactorizationKind::cholmod_ldlt)
      o.heat.mumps_min_vertices = 0;  // the rule does not apply (heat_factorization): one canonical spec
    // The LDLᵀ/LLᵀ check's thresholds (HeatResponseOptions): above them a scale is solved by LU.
    if (h.has("check")) {  // the key's spelling
      reject_both(h, "check", {"pivot_tolerance", "backward_error_tolerance"});
      const ConfigNode c = h["check"];
      o.heat.pivot_tolerance = c.get_double("pivot_tolerance", o.heat.pivot_tolerance);
      o.heat.backward_error_tolerance =
          c.get_double("backward_error_tolerance", o.heat.backward_error_tolerance);
      c.reject_unknown();
    }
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
  if (node.has("tensor")) {  // the key's spelling: the branch with its temperature
    reject_both(node, "tensor", {"tensor_branch", "tensor_temperature"});
    o.tensor_branch = true;
    o.tensor_temperature = node["tensor"]["temperature"].as_double();
    node["tensor"].reject_unknown();
  }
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
  if (o.scales_from_spectrum) o.spectrum = SpectrumSpec::parse(node, false);
  if (node.has("moments")) {
    o.moments.clear();
    for (const std::string& m : node["moments"].as_strings()) o.moments.push_back(moment_from_string(m));
    if (o.moments.empty()) node.fail("moments must not be empty");
  }
  return o;
}

// Options that cannot change the descriptor in this configuration stay out of the key (the
// factorisation of the other system, step_time with one step, the heat-method mode of another
// field, the tensor temperature without the branch, the noise seed without noise).
nlohmann::json DgmSpec::to_json() const {
  nlohmann::json j;
  std::vector<std::string> moment_names;
  for (Moment m : moments) moment_names.push_back(to_string(m));
  j["seeds"] = {{"count", seed_count}, {"mode", to_string(seed_mode)}, {"random_seed", random_seed}};
  j["heat"] = {{"scales", heat.scales},
               {"epsilon", heat.epsilon},
               {"system", to_string(heat.system)},
               {"steps", heat.steps}};
  if (split_step_time && heat.steps > 1) j["heat"]["step_time"] = "split";  // one step: the same solve
  // The factorisation changes round-off only; it is recorded but part of the key for honesty.
  j["heat"]["factorization"] = heat.system == HeatSystem::as_written
                                   ? to_string(heat.spd_factorization)
                                   : to_string(heat.indefinite_factorization);
  // The size rule: keyed only when not the default (a number, or `none` for cholmod_ldlt at every
  // size), so the keys of existing specs stay valid; `factorization: cholmod_ldlt` alone is the
  // default path. A descriptor's own key (DescriptorSpec::raw_key_json(vertices)) also names the
  // kind the rule picks for its mesh when that is not the spec's.
  if (heat.system == HeatSystem::paper && heat.indefinite_factorization == FactorizationKind::cholmod_ldlt &&
      heat.mumps_min_vertices != kDefaultMumpsMinVertices)
    j["heat"]["mumps_min_vertices"] =
        heat.mumps_min_vertices > 0 ? nlohmann::json(heat.mumps_min_vertices) : nlohmann::json("none");
  // The check's thresholds decide which factorisation a scale used; keyed only when not the
  // defaults, so the default keys do not change.
  const HeatResponseOptions defaults;
  if (heat.pivot_tolerance != defaults.pivot_tolerance ||
      heat.backward_error_tolerance != defaults.backward_error_tolerance)
    j["heat"]["check"] = {{"pivot_tolerance", heat.pivot_tolerance},
                          {"backward_error_tolerance", heat.backward_error_tolerance}};
  j["moments"] = moment_names;
  j["field"] = to_string(field);
  if (field == DgmField::heat_method_geodesic) j["heat_method_mode"] = to_string(heat_method_mode);
  if (scales_from_spectrum) {
    j["scales_from_spectrum"] = true;
    j["spectrum"] = spectrum.to_json();
  }
  if (tensor_branch) j["tensor"] = {{"temperature", tensor_temperature}};
  if (noise_sigma > 0) j["noise"] = {{"sigma", noise_sigma}, {"seed", noise_seed}};
  return j;
}

// ------------------------------------------------------------------------------------------ hks

HksOptions HksSpec::parse_options(const ConfigNode& node) {
  HksOptions o;
  o.num_times = static_cast<int>(node.get_int("count", o.num_times));
  const std::string grid = node.get_choice("grid", {"pyfm", "fixed", "sun"}, hks_grid_name(o.grid));
  o.grid = grid == "pyfm" ? HksTimeGrid::pyfm : grid == "sun" ? HksTimeGrid::sun : HksTimeGrid::fixed;
  o.keep_zero_mode = node.get_bool("keep_zero_mode", o.keep_zero_mode);
  o.scaled = node.get_bool("scaled", o.scaled);
  if (node.has("fixed")) {  // the key's spelling: [t0, base]
    reject_both(node, "fixed", {"fixed_t0", "fixed_base"});
    const std::vector<double> fixed = parse_tuple(node["fixed"], 2, "[fixed_t0, fixed_base]");
    o.fixed_t0 = fixed[0];
    o.fixed_base = fixed[1];
  }
  o.fixed_t0 = node.get_double("fixed_t0", o.fixed_t0);
  o.fixed_base = node.get_double("fixed_base", o.fixed_base);
  return o;
}

HksSpec HksSpec::parse(const ConfigNode& node) {
  HksSpec spec;
  spec.spectrum = SpectrumSpec::parse(node, true);
  static_cast<HksOptions&>(spec) = parse_options(node);
  return spec;
}

nlohmann::json HksSpec::to_json() const {
  nlohmann::json j = {{"spectrum", spectrum.to_json()},
                      {"count", num_times},
                      {"grid", hks_grid_name(grid)},
                      {"keep_zero_mode", keep_zero_mode},
                      {"scaled", scaled}};
  if (grid == HksTimeGrid::fixed) j["fixed"] = {fixed_t0, fixed_base};  // the other grids ignore them
  return j;
}

// ------------------------------------------------------------------------------------------ wks

WksOptions WksSpec::parse_options(const ConfigNode& node) {
  WksOptions o;
  o.num_energies = static_cast<int>(node.get_int("count", o.num_energies));
  o.grid =
      node.get_choice("grid", {"pyfm", "aubry"}, o.grid == WksEnergyGrid::pyfm ? "pyfm" : "aubry") == "pyfm"
          ? WksEnergyGrid::pyfm
          : WksEnergyGrid::aubry;
  o.variance_factor = node.get_double("variance_factor", o.variance_factor);
  o.zero_cutoff = node.get_double("zero_cutoff", o.zero_cutoff);
  o.scaled = node.get_bool("scaled", o.scaled);
  return o;
}

WksSpec WksSpec::parse(const ConfigNode& node) {
  WksSpec spec;
  spec.spectrum = SpectrumSpec::parse(node, true);
  static_cast<WksOptions&>(spec) = parse_options(node);
  return spec;
}

nlohmann::json WksSpec::to_json() const {
  return {{"spectrum", spectrum.to_json()},
          {"count", num_energies},
          {"grid", grid == WksEnergyGrid::pyfm ? "pyfm" : "aubry"},
          {"variance_factor", variance_factor},
          {"zero_cutoff", zero_cutoff},
          {"scaled", scaled}};
}

// ---------------------------------------------------------------------------------------- sihks

SihksSpec SihksSpec::parse(const ConfigNode& node) {
  SihksSpec o;
  o.spectrum = SpectrumSpec::parse(node, true);
  o.alpha = node.get_double("alpha", o.alpha);
  o.t0 = node.get_double("t0", o.t0);
  if (node.has("tau")) {  // the key's spelling: [tau_min, tau_max, tau_step]
    reject_both(node, "tau", {"tau_min", "tau_max", "tau_step"});
    const std::vector<double> tau = parse_tuple(node["tau"], 3, "[tau_min, tau_max, tau_step]");
    o.tau_min = tau[0];
    o.tau_max = tau[1];
    o.tau_step = tau[2];
  }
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
  return o;
}

nlohmann::json SihksSpec::to_json() const {
  nlohmann::json j = {{"spectrum", spectrum.to_json()},      {"alpha", alpha},           {"t0", t0},
                      {"tau", {tau_min, tau_max, tau_step}}, {"count", num_frequencies}, {"drop_dc", drop_dc},
                      {"keep_zero_mode", keep_zero_mode}};
  if (derivative != SihksDerivative::analytic) j["derivative"] = to_string(derivative);
  return j;
}

// ----------------------------------------------------------------------------------------- gmsd

GmsdSpec GmsdSpec::parse(const ConfigNode& node, MassType mass) {
  GmsdSpec g;
  if (node.has("signature") && node["signature"].is_map()) {
    // The key's spelling: the signature's own key {family, mass, spectrum, options...}.
    const ConfigNode s = node["signature"];
    reject_both(node, "signature", {"signature_options", "spectrum"});
    const std::string family = s.get_choice("family", {"hks", "wks"}, "");
    if (family.empty()) s.fail("missing key 'family' (hks or wks)");
    if (s.get_choice("mass", {"barycentric", "voronoi"}, mass_name(mass)) != mass_name(mass))
      s.fail("mass must be the descriptor's mass (" + mass_name(mass) + ")");
    if (family == "hks")
      g.signature = HksSpec::parse(s);
    else
      g.signature = WksSpec::parse(s);
    s.reject_unknown();
  } else {
    const std::string signature = node.get_choice("signature", {"hks", "wks"}, "hks");
    const SpectrumSpec spectrum = SpectrumSpec::parse(node, true);
    // The signature's own options, as in descriptors.yaml's hks / wks entries.
    const std::optional<ConfigNode> options = node.optional("signature_options");
    if (signature == "hks") {
      HksSpec hks;
      if (options) static_cast<HksOptions&>(hks) = HksSpec::parse_options(*options);
      hks.spectrum = spectrum;
      g.signature = hks;
    } else {
      WksSpec wks;
      if (options) static_cast<WksOptions&>(wks) = WksSpec::parse_options(*options);
      wks.spectrum = spectrum;
      g.signature = wks;
    }
    if (options) options->reject_unknown();
  }
  g.log_signature = node.get_bool("log_signature", g.log_signature);
  if (!node.get_bool("uniform_in_log_scale", true))
    node.fail("uniform_in_log_scale: false needs the time values; not supported from YAML");
  g.ring_weighting = node.get_choice("ring_weighting", {"uniform", "area"}, "uniform") == "area"
                         ? GmsdRingWeighting::area
                         : GmsdRingWeighting::uniform;
  g.include_center = node.get_bool("include_center", g.include_center);
  return g;
}

nlohmann::json GmsdSpec::to_json(MassType mass) const {
  nlohmann::json signature_key = std::visit([](const auto& s) { return s.to_json(); }, signature);
  signature_key["family"] = to_string(signature_family());
  signature_key["mass"] = mass_name(mass);
  return {{"signature", signature_key},
          {"log_signature", log_signature},
          {"ring_weighting", ring_weighting == GmsdRingWeighting::area ? "area" : "uniform"},
          {"include_center", include_center}};
}

DescriptorFamily GmsdSpec::signature_family() const {
  return std::holds_alternative<HksSpec>(signature) ? DescriptorFamily::hks : DescriptorFamily::wks;
}

const SpectrumSpec& GmsdSpec::spectrum() const {
  return std::visit([](const auto& s) -> const SpectrumSpec& { return s.spectrum; }, signature);
}

GmsdOptions GmsdSpec::options() const {
  GmsdOptions o;
  o.log_signature = log_signature;
  o.uniform_in_log_scale = true;
  o.ring_weighting = ring_weighting;
  o.include_center = include_center;
  return o;
}

// ------------------------------------------------------------ hks_cheb, hks_pade, hks_mr

HksChebyshevSpec HksChebyshevSpec::parse(const ConfigNode& node) {
  HksChebyshevSpec o;
  o.times = parse_times(node);
  o.degree = static_cast<int>(node.get_int("degree", o.degree));
  o.probes = static_cast<int>(node.get_int("probes", o.probes));
  o.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(o.seed)));
  return o;
}

nlohmann::json HksChebyshevSpec::to_json() const {
  return {{"times", times}, {"degree", degree}, {"probes", probes}, {"seed", seed}};
}

HksPadeSpec HksPadeSpec::parse(const ConfigNode& node) {
  HksPadeSpec o;
  o.times = parse_times(node);
  o.steps = static_cast<int>(node.get_int("steps", o.steps));
  o.probes = static_cast<int>(node.get_int("probes", o.probes));
  o.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(o.seed)));
  return o;
}

nlohmann::json HksPadeSpec::to_json() const {
  return {{"times", times}, {"steps", steps}, {"probes", probes}, {"seed", seed}};
}

HksMultiresolutionSpec HksMultiresolutionSpec::parse(const ConfigNode& node) {
  HksMultiresolutionSpec o;
  o.times = parse_times(node);
  o.landmarks = static_cast<int>(node.get_int("landmarks", o.landmarks));
  return o;
}

nlohmann::json HksMultiresolutionSpec::to_json() const {
  return {{"times", times}, {"landmarks", landmarks}};
}

// ----------------------------------------------------------------------------------------- lift

// tab:foundation-probe: `features: normals` renders and lifts here; `features: file` reads
// <dataset dir>/features/<feature_name>/<shape id>.npy (src/lift/npy.h).
LiftSpec LiftSpec::parse(const ConfigNode& node) {
  LiftSpec l;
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
  return l;
}

nlohmann::json LiftSpec::to_json() const {
  if (source == LiftSource::normals)
    return {{"features", "normals"},
            {"views", view.views},
            {"resolution", view.resolution},
            {"elevation_degrees", view.elevation_degrees},
            {"margin", view.margin}};
  // The file's content hash joins the key in Workspace::descriptor_key (not known here).
  return {{"features", "file"}, {"feature_name", feature_name}};
}

}  // namespace pr
