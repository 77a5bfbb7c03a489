#include "repro/dgm_details.h"

#include "operators/factorization.h"

namespace pr {

DgmDetails dgm_details_of(const DgmResult& result) {
  DgmDetails details;
  details.seeds = result.seeds;
  details.scales = result.scales;
  details.raw_stats = result.raw_stats;
  details.heat_solves = result.heat_solves;
  return details;
}

void to_json(nlohmann::json& j, const RawResponseStats& stats) {
  j = {{"negative_fraction", stats.negative_fraction}, {"min", stats.min}, {"max", stats.max}};
}

void from_json(const nlohmann::json& j, RawResponseStats& stats) {
  stats.negative_fraction = j.at("negative_fraction").get<double>();
  stats.min = j.at("min").get<double>();
  stats.max = j.at("max").get<double>();
}

void to_json(nlohmann::json& j, const HeatSolveReport& report) {
  j = {{"factorization", to_string(report.factorization)},
       {"lu_fallback", report.lu_fallback},
       {"fallback_reason", report.fallback_reason},
       {"backward_error", report.backward_error},
       {"smallest_pivot", report.smallest_pivot}};
}

void from_json(const nlohmann::json& j, HeatSolveReport& report) {
  report.factorization = factorization_from_string(j.at("factorization").get<std::string>());
  report.lu_fallback = j.at("lu_fallback").get<bool>();
  report.fallback_reason = j.at("fallback_reason").get<std::string>();
  report.backward_error = j.at("backward_error").get<double>();
  report.smallest_pivot = j.at("smallest_pivot").get<double>();
}

void to_json(nlohmann::json& j, const DgmDetails& details) {
  j = {{"seeds", details.seeds}, {"scales", details.scales}, {"raw_response_stats", details.raw_stats}};
  if (details.has_heat_solves) j["heat_solves"] = details.heat_solves;
}

void from_json(const nlohmann::json& j, DgmDetails& details) {
  details.seeds = j.at("seeds").get<std::vector<int>>();
  details.scales = j.at("scales").get<std::vector<double>>();
  details.raw_stats = j.at("raw_response_stats").get<std::vector<RawResponseStats>>();
  details.has_heat_solves = j.contains("heat_solves");
  details.heat_solves = details.has_heat_solves ? j["heat_solves"].get<std::vector<HeatSolveReport>>()
                                                : std::vector<HeatSolveReport>{};
}

double mean_negative_fraction(const DgmDetails& details) {
  double sum = 0;
  for (const RawResponseStats& s : details.raw_stats) sum += s.negative_fraction;
  return sum / static_cast<double>(details.raw_stats.size());
}

}  // namespace pr
