// tab:negative-insights: the paper's negative results, each observation sentence written from the
// run records of the tables it summarises (numbers and direction words computed, never typed in).
#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

std::string join(const std::vector<std::string>& parts) {
  std::string joined;
  for (std::size_t i = 0; i < parts.size(); ++i) joined += (i ? "; " : "") + parts[i];
  return joined;
}

struct Observation {
  std::string text;
  bool agrees = false;
  nlohmann::json numbers = nlohmann::json::object();
};

// Row 1: approximations vs eigensolver HKS (time) and vs the matched-retrieval references (mAP).
Observation approximations(const ConfigNode& node, const RecordView& retrieval, const RecordView& timing,
                           const RecordView& exact_timing, const std::vector<std::string>& roles) {
  const auto approx = node["approximations"].as_strings();
  const auto references = node["references"].as_strings();
  const std::string exact = node["exact"].as_string();
  Observation o;
  std::vector<std::string> parts;
  bool all_below = true, any_faster = false;
  for (const auto& role : roles) {
    double best_approx = -1, best_reference = -1;
    std::string best_approx_name, best_reference_name;
    for (const auto& name : approx)
      if (auto m = retrieval.retrieval(role, name); m && m->map > best_approx)
        best_approx = m->map, best_approx_name = name;
    for (const auto& name : references)
      if (auto m = retrieval.retrieval(role, name); m && m->map > best_reference)
        best_reference = m->map, best_reference_name = name;
    if (best_approx < 0 || best_reference < 0) continue;
    all_below = all_below && best_approx < best_reference;
    o.numbers[role] = {{"best_approximation", best_approx_name},
                       {"best_approximation_map", best_approx},
                       {"best_reference", best_reference_name},
                       {"best_reference_map", best_reference}};
    parts.push_back(fmt::format("{}: best approximation {} {} vs {} {}", role, best_approx_name,
                                format_number(best_approx), best_reference_name,
                                format_number(best_reference)));
  }
  // Timing: the fastest approximation against exact HKS, on the first dataset with both.
  std::string timing_text;
  for (const auto& role : roles) {
    const std::optional<TimingCell> exact_cell = exact_timing.timing(role, exact);
    double fastest = std::numeric_limits<double>::infinity();
    std::string fastest_name;
    for (const auto& name : approx)
      if (auto t = timing.timing(role, name); t && t->seconds_per_shape < fastest)
        fastest = t->seconds_per_shape, fastest_name = name;
    if (!exact_cell || fastest_name.empty()) continue;
    const double exact_seconds = exact_cell->seconds_per_shape;
    any_faster = fastest < exact_seconds;
    o.numbers[role]["fastest_approximation"] = fastest_name;
    o.numbers[role]["fastest_seconds"] = fastest;
    o.numbers[role]["exact_seconds"] = exact_seconds;
    timing_text =
        fmt::format("{} takes {:.3f} s per shape against {:.3f} s for eigensolver {} ({})", fastest_name,
                    fastest, exact_seconds, exact, any_faster ? "faster" : "not faster");
    break;
  }
  if (parts.empty()) {
    o.text = "not available: the source tables produced no values";
    return o;
  }
  o.text =
      (timing_text.empty() ? std::string() : timing_text + "; ") + "matched-retrieval mAP " + join(parts) +
      (all_below ? " -- below the references on every dataset." : " -- not below the references everywhere.");
  o.agrees = all_below && any_faster;  // paper: faster, but far below WKS and GMSD-HKS
  return o;
}

// Row 2: DGM mAP against the number of implicit heat steps (tab:heat-steps, one aggregation block).
Observation multistep(const ConfigNode& node, const RecordView& values,
                      const std::vector<std::string>& roles) {
  const std::string aggregation = node["aggregation"].as_string();
  // The paper's claim is two claims, each on its own dataset: one step best on one, non-monotonic on the
  // other.
  const std::string one_step_best_on = node["one_step_best_on"].as_string();
  const std::string nonmonotonic_on = node["nonmonotonic_on"].as_string();
  Observation o;
  std::vector<std::string> parts;
  bool one_step_best = false, nonmonotonic = false;
  for (const std::string& role : roles) {
    std::vector<std::pair<std::string, double>> curve;  // steps label → mAP, in record order
    for (const std::string& row : values.rows(role)) {
      const std::string prefix = aggregation + " / ";
      if (row.rfind(prefix, 0) != 0) continue;
      if (auto m = values.retrieval(role, row)) curve.emplace_back(row.substr(prefix.size()), m->map);
    }
    if (curve.size() < 2) continue;
    std::sort(curve.begin(), curve.end(),
              [](const auto& a, const auto& b) { return std::stod(a.first) < std::stod(b.first); });
    const auto best = std::max_element(curve.begin(), curve.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    bool increasing = true, decreasing = true;
    for (std::size_t i = 1; i < curve.size(); ++i) {
      increasing = increasing && curve[i].second >= curve[i - 1].second;
      decreasing = decreasing && curve[i].second <= curve[i - 1].second;
    }
    const bool this_nonmonotonic = !increasing && !decreasing;
    if (role == one_step_best_on) one_step_best = best == curve.begin();
    if (role == nonmonotonic_on) nonmonotonic = this_nonmonotonic;
    std::string series;
    for (std::size_t i = 0; i < curve.size(); ++i)
      series += fmt::format("{}{} step{} {}", i ? ", " : "", curve[i].first, curve[i].first == "1" ? "" : "s",
                            format_number(curve[i].second));
    parts.push_back(fmt::format("{}: {} (best at {} step{}{})", role, series, best->first,
                                best->first == "1" ? "" : "s",
                                this_nonmonotonic ? ", non-monotonic"
                                : increasing      ? ", increasing"
                                                  : ", decreasing"));
    o.numbers[role] = {
        {"best_steps", best->first}, {"best_map", best->second}, {"monotonic", !this_nonmonotonic}};
  }
  if (parts.empty()) {
    o.text = "not available: tab:heat-steps produced no values";
    return o;
  }
  o.text = fmt::format("{} mAP: ", aggregation) + join(parts) + ".";
  o.agrees = one_step_best && nonmonotonic;
  return o;
}

// Row 3: linear whitening against the hand normalisation under each aggregation (tab:dgm-linear).
Observation linear_whitening(const ConfigNode& node, const RecordView& values,
                             const std::vector<std::string>& roles) {
  const std::string linear = node["linear"].as_string();
  const std::string nonlinear = node["nonlinear"].as_string();
  Observation o;
  std::vector<std::string> parts;
  bool vlad_helps = true, pooled_helps = false;
  int compared = 0;
  for (const auto& role : roles) {
    const nlohmann::json* reproduced = values.reproduced(role, linear);
    if (reproduced == nullptr || !reproduced->is_object()) continue;
    for (const auto& [aggregation, scores] : reproduced->items()) {
      const auto linear_cell = values.retrieval(role, linear, aggregation);
      const auto nonlinear_cell = values.retrieval(role, nonlinear, aggregation);
      if (!linear_cell || !nonlinear_cell) continue;
      const double with_linear = linear_cell->map, with_nonlinear = nonlinear_cell->map;
      const bool helps = with_linear > with_nonlinear;
      std::string lowered = aggregation;
      std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (lowered == "vlad")
        vlad_helps = vlad_helps && helps;
      else
        pooled_helps = pooled_helps || helps;
      ++compared;
      parts.push_back(fmt::format("{} {}: {} {} vs {} {} ({})", role, aggregation, linear,
                                  format_number(with_linear), nonlinear, format_number(with_nonlinear),
                                  helps ? "improves" : "does not improve"));
      o.numbers[role][aggregation] = {{"linear", with_linear}, {"nonlinear", with_nonlinear}};
    }
  }
  if (compared == 0) {
    o.text = "not available: tab:dgm-linear produced no values";
    return o;
  }
  o.text = join(parts) + ".";
  o.agrees = vlad_helps && !pooled_helps;  // paper: improves the VLAD variant but not the pooled one
  return o;
}

// Row 4: lifted view features against the geometry descriptors in retrieval (tab:foundation-probe).
Observation foundation(const ConfigNode& node, const RecordView& values,
                       const std::vector<std::string>& roles) {
  const auto lifted = node["lifted"].as_strings();
  const auto geometry = node["geometry"].as_strings();
  Observation o;
  std::vector<std::string> parts;
  bool lifts_below = true;
  int compared = 0;
  for (const auto& role : roles) {
    if (!values.has(role)) continue;
    double weakest_geometry = std::numeric_limits<double>::infinity();
    std::string weakest_name;
    for (const auto& name : geometry)
      if (auto m = values.retrieval(role, name); m && m->map < weakest_geometry)
        weakest_geometry = m->map, weakest_name = name;
    if (weakest_name.empty()) continue;
    std::string geometry_text;
    for (const auto& name : geometry)
      if (auto m = values.retrieval(role, name))
        geometry_text += (geometry_text.empty() ? "" : ", ") + name + " " + format_number(m->map);
    for (const auto& name : lifted) {
      if (auto m = values.retrieval(role, name)) {
        const bool below = m->map < weakest_geometry;
        lifts_below = lifts_below && below;
        ++compared;
        o.numbers[role][name] = m->map;
        parts.push_back(fmt::format("{} {}: mAP {} ({} every geometry descriptor)", role, name,
                                    format_number(m->map), below ? "below" : "not below"));
      } else if (const std::string why = values.unavailable_reason(role, name); !why.empty()) {
        o.numbers[role][name] = why;
        parts.push_back(fmt::format("{} {}: {}", role, name, why));
      }
    }
    parts.push_back(fmt::format("{} geometry: {}", role, geometry_text));
  }
  if (parts.empty()) {
    o.text = "not available: tab:foundation-probe produced no values";
    return o;
  }
  o.text = join(parts) + ".";
  o.agrees = compared > 0 && lifts_below;  // paper: the DINOv2 lift stays below WKS, DGM and GMSD-HKS
  return o;
}

// Row 5: nearest-neighbour correspondence against functional-map refinement (tab:pyfm-correspondence).
Observation solver(const ConfigNode& node, const RecordView& values, const std::vector<std::string>& roles) {
  const std::string descriptor = node["descriptor"].as_string();
  Observation o;
  std::vector<std::string> parts;
  bool best_nn = true, worst_fm = true;
  int compared = 0;
  for (const auto& role : roles) {
    const std::optional<CorrespondenceCell> cell = values.correspondence(role, descriptor);
    if (!cell) continue;
    const double nn = cell->nn_error, fm = cell->pyfm_error;
    int nn_rank = 1, fm_rank = 1, methods = 1;
    for (const std::string& row : values.rows(role)) {
      if (row == descriptor) continue;
      const std::optional<CorrespondenceCell> other = values.correspondence(role, row);
      if (!other) continue;
      ++methods;
      nn_rank += other->nn_error < nn;
      fm_rank += other->pyfm_error < fm;
    }
    ++compared;
    best_nn = best_nn && nn_rank == 1;
    worst_fm = worst_fm && fm_rank == methods;
    o.numbers[role] = {{"nn_error", nn},
                       {"pyfm_error", fm},
                       {"nn_rank", nn_rank},
                       {"pyfm_rank", fm_rank},
                       {"methods", methods}};
    parts.push_back(fmt::format(
        "{} {}: NN geodesic error {} (rank {} of {}), after functional maps + ZoomOut {} (rank {} of {})",
        role, descriptor, format_number(nn), nn_rank, methods, format_number(fm), fm_rank, methods));
  }
  if (compared == 0) {
    o.text = "not available: tab:pyfm-correspondence produced no values";
    return o;
  }
  o.text = join(parts) + ".";
  o.agrees = best_nn && worst_fm;  // paper: best NN correspondence, worst after refinement
  return o;
}

// The observation of row `key` from the records of its `source` tables, in the order listed.
Observation observe(const std::string& key, const ConfigNode& row, const std::vector<RecordView>& sources,
                    const std::vector<std::string>& roles) {
  if (key == "approximations") {
    if (sources.size() != 3)
      row["source"].fail("needs [retrieval table, approximation timing table, HKS timing table]");
    return approximations(row, sources[0], sources[1], sources[2], roles);
  }
  if (sources.empty()) row["source"].fail("needs a source table");
  if (key == "multistep") return multistep(row, sources[0], roles);
  if (key == "linear_whitening") return linear_whitening(row, sources[0], roles);
  if (key == "foundation") return foundation(row, sources[0], roles);
  if (key == "solver") return solver(row, sources[0], roles);
  row.fail("unknown row (approximations, multistep, linear_whitening, foundation, solver)");
}

}  // namespace

ExperimentOutput run_tab_negative_insights(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const ConfigNode rows = config["rows"];
  ExperimentOutput output = open_table_run(context, columns);
  std::vector<std::string> roles;
  for (const auto& column : columns)
    if (column.manifest) roles.push_back(column.role);

  Table table = paper_table(context);
  table.columns = {Column::paragraph("Question tested", 0.25), Column::paragraph("Observation", 0.31),
                   Column::paragraph("Design lesson", 0.32)};
  for (const std::string& key : rows.keys()) {
    const ConfigNode row = rows[key];
    const std::vector<std::string> sources = row["source"].as_strings();
    std::vector<RecordView> sources_read;
    for (const auto& label : sources) sources_read.emplace_back(context.dependency_values(label));
    const Observation observation = observe(key, row, sources_read, roles);
    row.allow({"question", "lesson"});
    row.reject_unknown();
    output.values["rows"][key] = {{"question", row["question"].as_string()},
                                  {"observation", observation.text},
                                  {"numbers", observation.numbers},
                                  {"agrees_with_paper", observation.agrees},
                                  {"sources", sources}};
    Row table_row;
    table_row.cells = {Cell::text(row["question"].as_string()), Cell::text(observation.text),
                       Cell::text(row["lesson"].as_string())};
    table.rows.push_back(std::move(table_row));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
