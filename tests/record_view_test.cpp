// RecordView and the typed run-record cells (src/repro/record_view.h): what the summary tables read
// from the records of the tables they summarise.
#include <doctest/doctest.h>

#include <string>

#include "repro/record_view.h"

using namespace pr;

namespace {

// values.<role>.<row> entries as record_value writes them.
nlohmann::json cell(const nlohmann::json& reproduced) {
  return {{"dataset", "synth_faust_reg"},
          {"published", "synthetic: no published value"},
          {"reproduced", reproduced}};
}

RecordView sample_record() {
  nlohmann::json values;
  values["faust_reg"]["DGM"] = cell({{"map", 0.43}, {"top1", 0.33}});
  values["faust_reg"]["WKS"] =
      cell({{"map", 0.9}, {"top1", 0.88}, {"seconds_per_shape", 0.5}, {"shapes_timed", 9}});
  values["faust_reg"]["text only"] = cell("not available: needs DINOv2 features (/x/features.npy)");
  values["faust_reg"]["status"] = cell({{"status", "not available: no model (see log)"}, {"detail", "long"}});
  values["faust_reg"]["no top1"] = cell({{"map", 0.5}});
  values["faust_reg"]["NaN map"] = cell({{"map", nullptr}, {"top1", 0.1}});
  values["faust_reg"]["linear"] =
      cell({{"VLAD", {{"map", 0.6}, {"top1", 0.5}}}, {"pooled", {{"map", 0.4}, {"top1", 0.3}}}});
  values["faust_reg"]["pair"] = cell({{"nn_error", 0.1},
                                      {"nn_hit", 0.7},
                                      {"pyfm_error", 0.05},
                                      {"pyfm_hit", 0.9},
                                      {"spread", {{"nn_error", 0.01}}}});
  values["faust_reg"]["bare"] = {{"dataset", "synth_faust_reg"}};
  values["cross_shape_alignment"] = {{"unavailable", "tab:csas-extended failed"}};
  return RecordView(values);
}

}  // namespace

TEST_CASE("cells: to_json and from_json are inverse, and a missing or non-numeric field throws") {
  const RetrievalCell r{0.25, 0.5};
  const RetrievalCell back = nlohmann::json(r).get<RetrievalCell>();
  CHECK(back.map == 0.25);
  CHECK(back.top1 == 0.5);
  CHECK(nlohmann::json(r) == nlohmann::json({{"map", 0.25}, {"top1", 0.5}}));
  const TimingCell t = nlohmann::json({{"seconds_per_shape", 1.5}, {"shapes_timed", 10}}).get<TimingCell>();
  CHECK(t.seconds_per_shape == 1.5);
  CHECK(t.shapes_timed == 10);
  CHECK(nlohmann::json(t) == nlohmann::json({{"seconds_per_shape", 1.5}, {"shapes_timed", 10}}));
  const CorrespondenceCell c{0.1, 0.2, 0.3, 0.4};
  const nlohmann::json cj = c;
  CHECK(cj.at("pyfm_hit") == 0.4);
  CHECK(cj.get<CorrespondenceCell>().nn_hit == 0.2);
  CHECK_THROWS(nlohmann::json({{"map", 0.1}}).get<RetrievalCell>());
  CHECK_THROWS(nlohmann::json({{"map", "0.1"}, {"top1", 0.2}}).get<RetrievalCell>());
  CHECK_THROWS(nlohmann::json({{"map", nullptr}, {"top1", 0.2}}).get<RetrievalCell>());
  CHECK_THROWS(nlohmann::json({{"map", true}, {"top1", 0.2}}).get<RetrievalCell>());
}

TEST_CASE("RecordView: typed accessors read present cells and say nullopt for absent or textual ones") {
  const RecordView view = sample_record();
  CHECK(view.has("faust_reg"));
  CHECK_FALSE(view.has("tosca"));
  CHECK(view.has("faust_reg", "DGM"));
  CHECK_FALSE(view.has("faust_reg", "HKS"));
  CHECK_FALSE(view.has("tosca", "DGM"));

  const auto dgm = view.retrieval("faust_reg", "DGM");
  REQUIRE(dgm);
  CHECK(dgm->map == 0.43);
  CHECK(dgm->top1 == 0.33);
  CHECK(view.retrieval("faust_reg", "WKS")->map == 0.9);  // extra fields are ignored
  CHECK_FALSE(view.retrieval("faust_reg", "HKS"));
  CHECK_FALSE(view.retrieval("tosca", "DGM"));
  CHECK_FALSE(view.retrieval("faust_reg", "text only"));
  CHECK_FALSE(view.retrieval("faust_reg", "no top1"));
  CHECK_FALSE(view.retrieval("faust_reg", "NaN map"));
  CHECK_FALSE(view.retrieval("faust_reg", "bare"));
  CHECK_FALSE(view.retrieval("cross_shape_alignment", "unavailable"));  // not a row object

  CHECK(view.retrieval("faust_reg", "linear", "VLAD")->map == 0.6);
  CHECK(view.retrieval("faust_reg", "linear", "pooled")->top1 == 0.3);
  CHECK_FALSE(view.retrieval("faust_reg", "linear", "PCA"));
  CHECK_FALSE(view.retrieval("faust_reg", "DGM", "map"));  // a number, not a cell

  const auto timing = view.timing("faust_reg", "WKS");
  REQUIRE(timing);
  CHECK(timing->seconds_per_shape == 0.5);
  CHECK(timing->shapes_timed == 9);
  CHECK_FALSE(view.timing("faust_reg", "DGM"));

  const auto pair = view.correspondence("faust_reg", "pair");
  REQUIRE(pair);
  CHECK(pair->nn_error == 0.1);
  CHECK(pair->pyfm_error == 0.05);
  CHECK_FALSE(view.correspondence("faust_reg", "DGM"));

  CHECK(view.number("faust_reg", "WKS", {"seconds_per_shape"}) == 0.5);
  CHECK(view.number("faust_reg", "linear", {"VLAD", "map"}) == 0.6);
  CHECK(view.number("faust_reg", "pair", {"spread", "nn_error"}) == 0.01);
  CHECK_FALSE(view.number("faust_reg", "linear", {"VLAD"}));  // an object, not a number
  CHECK_FALSE(view.number("faust_reg", "NaN map", {"map"}));
  CHECK_FALSE(view.number("faust_reg", "text only", {"map"}));
  CHECK(view.reproduced("faust_reg", "bare") == nullptr);
}

TEST_CASE("RecordView: rows in record order and the brief reason of a cell without a number") {
  const RecordView view = sample_record();
  const std::vector<std::string> rows = view.rows("faust_reg");
  CHECK(rows == std::vector<std::string>{"DGM", "NaN map", "WKS", "bare", "linear", "no top1", "pair",
                                         "status", "text only"});
  CHECK(view.rows("tosca").empty());
  CHECK(view.unavailable_reason("faust_reg", "text only") == "not available: needs DINOv2 features");
  CHECK(view.unavailable_reason("faust_reg", "status") == "not available: no model");
  CHECK(view.unavailable_reason("faust_reg", "DGM").empty());
  CHECK(view.unavailable_reason("tosca", "DGM").empty());
  CHECK(brief_reason("plain") == "plain");
}

TEST_CASE("cells: EffectCell and RobustnessCell round-trip through the record's JSON, key for key") {
  // As tab:protocol-cascade and tab:robustness-full-grid record them (ref run, faust_reg).
  const nlohmann::json effect_json = {
      {"effect", -0.0638},
      {"from",
       {{{"row", "vlad / 1"}, {"table", "tab:heat-steps"}, {"value", "map"}},
        {{"row", "pooled / 1"}, {"table", "tab:heat-steps"}, {"value", "map"}}}}};
  const EffectCell effect = effect_json.get<EffectCell>();
  CHECK(effect.effect == -0.0638);
  REQUIRE(effect.from.size() == 2);
  CHECK(effect.from[1] == CellSource{"tab:heat-steps", "pooled / 1", "map"});
  CHECK(nlohmann::json(effect) == effect_json);
  CHECK(nlohmann::json(effect).dump() == effect_json.dump());
  CHECK_THROWS(nlohmann::json({{"effect", 0.1}}).get<EffectCell>());
  CHECK_THROWS(nlohmann::json({{"effect", nullptr}, {"from", nlohmann::json::array()}}).get<EffectCell>());

  const nlohmann::json robust_json = {{"clean_map", 0.43},        {"drop", -0.09},
                                      {"mean_vertex_ratio", 0.6}, {"perturbed_map", 0.52},
                                      {"perturbed_top1", 0.44},   {"severity", 0.6}};
  const RobustnessCell robust = robust_json.get<RobustnessCell>();
  CHECK(robust.drop == -0.09);
  CHECK(robust.severity == 0.6);
  CHECK(robust.mean_vertex_ratio == 0.6);
  CHECK(robust.perturbed_top1 == 0.44);
  CHECK(nlohmann::json(robust).dump() == robust_json.dump());
  nlohmann::json no_severity = robust_json;
  no_severity.erase("severity");
  CHECK_THROWS(no_severity.get<RobustnessCell>());
}

TEST_CASE("RecordView: effect, robustness and dataset accessors read their cells, nullopt otherwise") {
  nlohmann::json values;
  values["faust_reg"]["aggregation"] =
      cell({{"effect", 0.25}, {"from", {{{"table", "t"}, {"row", "r"}, {"value", "map"}}}}});
  values["faust_reg"]["noise / 0.010"] = cell({{"DGM-VLAD",
                                                {{"drop", 0.1},
                                                 {"clean_map", 0.5},
                                                 {"perturbed_map", 0.4},
                                                 {"perturbed_top1", 0.3},
                                                 {"mean_vertex_ratio", 1.0},
                                                 {"severity", 0.01}}},
                                               {"HKS-VLAD", {{"drop", 0.2}}}});
  values["faust_reg"]["text"] = cell("not available: x");
  const RecordView view(values);
  REQUIRE(view.effect("faust_reg", "aggregation"));
  CHECK(view.effect("faust_reg", "aggregation")->effect == 0.25);
  CHECK(view.effect("faust_reg", "aggregation")->from.at(0).table == "t");
  CHECK_FALSE(view.effect("faust_reg", "text"));
  CHECK_FALSE(view.effect("tosca", "aggregation"));
  const auto dgm = view.robustness("faust_reg", "noise / 0.010", "DGM-VLAD");
  REQUIRE(dgm);
  CHECK(dgm->drop == 0.1);
  CHECK(dgm->severity == 0.01);
  CHECK_FALSE(view.robustness("faust_reg", "noise / 0.010", "HKS-VLAD"));  // incomplete cell
  CHECK_FALSE(view.robustness("faust_reg", "noise / 0.010", "WKS-VLAD"));
  CHECK_FALSE(view.robustness("faust_reg", "text", "DGM-VLAD"));
  CHECK(view.dataset("faust_reg", "aggregation") == "synth_faust_reg");
  CHECK(view.dataset("faust_reg", "missing").empty());
  CHECK(view.dataset("tosca", "aggregation").empty());
}
