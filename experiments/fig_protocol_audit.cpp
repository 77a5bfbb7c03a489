// fig:protocol-audit: the protocol cascade (repro/protocols.h protocol_cascade()) drawn as a flow of
// stages, each with the settings the paper configs use and the measured mAP effects of
// tab:protocol-cascade under the stage they belong to.
#include <fmt/format.h>

#include "common.h"
#include "experiments.h"
#include "figures/figure.h"

namespace pr::experiments {

ExperimentOutput run_fig_protocol_audit(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const DescriptorSpec dgm = descriptor_from_method(context, config["descriptor"]);
  config["descriptor"].reject_unknown();
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  const ConfigNode effects = config["effects"];  // stage name -> list of tab:protocol-cascade factors
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> stage_effects;
  for (const std::string& stage : effects.keys()) {
    const bool known = std::any_of(protocol_cascade().begin(), protocol_cascade().end(),
                                   [&](const CascadeStage& s) { return s.name == stage; });
    if (!known) effects[stage].fail("not a cascade stage (see protocol_cascade() in src/repro/protocols.h)");
    const ConfigNode list = effects[stage];
    for (std::size_t i = 0; i < list.size(); ++i) {
      stage_effects[stage].emplace_back(list.at(i)["factor"].as_string(), list.at(i)["short"].as_string());
      list.at(i).reject_unknown();
    }
  }
  config.allow({"caption"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  const RecordView cascade(context.dependency_values("tab:protocol-cascade"));

  // What the paper configs choose at each stage, read from the parsed specs, not restated.
  const nlohmann::json descriptor = dgm.to_json();
  const auto join = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + fmt::format("{:g}", x);
    return s;
  };
  std::map<std::string, std::vector<std::string>> settings = {
      {"field",
       {"implicit heat (Eq. 1-2), sign: " + to_string(dgm.dgm().heat.system),
        "t = {" + join(dgm.dgm().heat.scales) + "}",
        std::to_string(dgm.dgm().seed_count) + " seeds, " + to_string(dgm.dgm().seed_mode),
        "steps = " + std::to_string(dgm.dgm().heat.steps)}},
      {"local descriptor",
       {"DGM: " + std::to_string(dgm.dgm().moments.size()) + " moments x " +
            std::to_string(dgm.dgm().heat.scales.size()) + " scales",
        "vs HKS / WKS / SI-HKS / GMSD"}},
      {"normalisation", {"scope: " + to_string(dgm.normalization), "z-score + signed log"}},
      {"aggregation",
       {to_string(protocol.kind) + ", PCA " + std::to_string(protocol.pca_dimensions),
        std::string(protocol.vlad.signed_sqrt ? "signed sqrt " : "") +
            (protocol.vlad.intra_l2 ? "intra-L2 " : "") + (protocol.vlad.global_l2 ? "L2" : "")}},
      {"codebook",
       {"k-means++, " + std::to_string(protocol.kmeans.clusters) + " clusters",
        "seed " + std::to_string(protocol.kmeans.seed) + ", all-fit"}},
      {"metric", {"cosine distance", "leave-one-out mAP / top-1"}},
      {"solver interface", {"functional maps / CSAS", "(tab:pyfm-*, tab:csas-*)"}}};

  std::vector<FlowStage> stages;
  nlohmann::json drawn = nlohmann::json::array();
  for (const CascadeStage& stage : protocol_cascade()) {
    FlowStage flow{stage.name, settings[stage.name], {}};
    for (const auto& [factor, label] : stage_effects[stage.name]) {
      for (const auto& column : columns) {
        const std::optional<EffectCell> cell = cascade.effect(column.role, factor);
        if (!cell) continue;
        const double effect = cell->effect;
        const bool spread = factor.find("std") != std::string::npos;
        flow.notes.push_back(
            fmt::format("{} {}: {}", column.display, label,
                        spread ? fmt::format("{:.3f}", effect) : fmt::format("{:+.3f}", effect)));
        drawn.push_back(
            {{"stage", stage.name}, {"dataset", column.name}, {"factor", factor}, {"effect", effect}});
      }
    }
    flow.lines.push_back(stage.code);
    stages.push_back(std::move(flow));
  }
  const std::filesystem::path base = context.output_dir / "fig_protocol_audit";
  write_flow_diagram(base, stages, config["caption"].as_string());
  output.files = {base.string() + ".pdf", base.string() + ".png"};
  output.values["stages"] = [&] {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& s : stages) j.push_back({{"name", s.title}, {"lines", s.lines}, {"notes", s.notes}});
    return j;
  }();
  output.values["effects"] = drawn;
  output.values["descriptor"] = descriptor;
  return output;
}

}  // namespace pr::experiments
