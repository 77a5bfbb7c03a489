#pragma once
// The side outputs of one shape's DGM computation, stored beside its cached descriptor (cache stage
// `dgm_details`, docs/run-record.md#heat_solves) and read back by the tables that need the seeds or
// the raw Eq. 1 responses. to_json writes exactly the blob the cache has always held, so entries
// written before this type existed read back unchanged (to_json(from_json(j)) == j).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "descriptors/dgm.h"
#include "fields/heat_response.h"

namespace pr {

struct DgmDetails {
  std::vector<int> seeds;                    // the seed vertices, in the order of the descriptor's fields
  std::vector<double> scales;                // the time scales actually used (fixed or adaptive)
  std::vector<RawResponseStats> raw_stats;   // one per scale: the raw responses before clipping
  std::vector<HeatSolveReport> heat_solves;  // implicit_heat: how each scale was solved; empty otherwise
  // False for a cache entry written before the solves were recorded (counted apart in heat_solves).
  bool has_heat_solves = true;
};

// The details of a computed DgmResult (everything but the moments).
DgmDetails dgm_details_of(const DgmResult& result);

// JSON keys: seeds, scales, raw_response_stats [{negative_fraction, min, max}], heat_solves
// [{factorization, lu_fallback, fallback_reason, backward_error, smallest_pivot}].
void to_json(nlohmann::json& j, const DgmDetails& details);
void from_json(const nlohmann::json& j,
               DgmDetails& details);  // nlohmann::json::exception on a malformed blob
void to_json(nlohmann::json& j, const RawResponseStats& stats);
void from_json(const nlohmann::json& j, RawResponseStats& stats);
void to_json(nlohmann::json& j, const HeatSolveReport& report);
void from_json(const nlohmann::json& j, HeatSolveReport& report);

// Mean over the scales of the fraction of raw responses below zero (NaN without scales).
double mean_negative_fraction(const DgmDetails& details);

}  // namespace pr
