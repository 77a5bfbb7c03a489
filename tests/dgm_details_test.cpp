// DgmDetails (src/repro/dgm_details.h): the typed side outputs of a DGM computation and the cache
// blob they are stored as. The blob's bytes must not change (existing caches stay valid), so the
// tests pin them: a blob copied from a real cache, and the blob the workspace writes today against
// the format as it was written before the type existed.
#include <doctest/doctest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "operators/laplacian.h"
#include "repro/dgm_details.h"
#include "repro/workspace.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace pr;

namespace {

// A `dgm_details` payload copied verbatim from a cache written by `paper_repro all --synthetic-size
// small` at 56fa55d (implicit-heat DGM of a synthetic FAUST shape; scale 0.01 fell back to LU).
const char* const kRealBlob =
    R"({"heat_solves":[{"backward_error":1.9028905888136603e-16,"factorization":"umfpack_lu","fallback_reason":"cholmod_ldlt: backward error 1.02e-12 > 1e-12","lu_fallback":true,"smallest_pivot":0.009025083287349023},{"backward_error":8.451850883181201e-15,"factorization":"cholmod_ldlt","fallback_reason":"","lu_fallback":false,"smallest_pivot":0.009332794751070702},{"backward_error":3.02719615009537e-15,"factorization":"cholmod_ldlt","fallback_reason":"","lu_fallback":false,"smallest_pivot":0.05794283658764191},{"backward_error":5.887061667936854e-16,"factorization":"cholmod_ldlt","fallback_reason":"","lu_fallback":false,"smallest_pivot":0.03017100478851051}],"raw_response_stats":[{"max":545671.679373282,"min":-494382.8958072729,"negative_fraction":0.5011194844910442},{"max":92193485.90143466,"min":-20167257.671346415,"negative_fraction":0.4943206640454347},{"max":28361.223076540664,"min":-26235.613678649675,"negative_fraction":0.4850644386194845},{"max":6050269095.095762,"min":-4983424639.482612,"negative_fraction":0.5}],"scales":[0.01,0.03,0.07,0.15],"seeds":[1846,2711,2725,2457,655,1935,393,1120,192,2599,2706,79,1099,2850,1410,2197,2956,2636,1064,539,1043,1470,1667,40]})";

struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("pr_dgm_details_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

// The blob as Workspace wrote it before DgmDetails existed (56fa55d, workspace.cpp compute_raw).
nlohmann::json legacy_blob(const DgmResult& result) {
  nlohmann::json stats = nlohmann::json::array();
  for (const RawResponseStats& s : result.raw_stats)
    stats.push_back({{"negative_fraction", s.negative_fraction}, {"min", s.min}, {"max", s.max}});
  nlohmann::json solves = nlohmann::json::array();
  for (const HeatSolveReport& s : result.heat_solves)
    solves.push_back({{"factorization", to_string(s.factorization)},
                      {"lu_fallback", s.lu_fallback},
                      {"fallback_reason", s.fallback_reason},
                      {"backward_error", s.backward_error},
                      {"smallest_pivot", s.smallest_pivot}});
  return {{"seeds", result.seeds},
          {"scales", result.scales},
          {"raw_response_stats", stats},
          {"heat_solves", solves}};
}

}  // namespace

TEST_CASE("DgmDetails: a real cache blob reads into named fields and writes back byte for byte") {
  const nlohmann::json blob = nlohmann::json::parse(kRealBlob);
  const DgmDetails details = blob.get<DgmDetails>();
  REQUIRE(details.seeds.size() == 24);
  CHECK(details.seeds.front() == 1846);
  CHECK(details.scales == std::vector<double>{0.01, 0.03, 0.07, 0.15});
  REQUIRE(details.raw_stats.size() == 4);
  CHECK(details.raw_stats[3].negative_fraction == 0.5);
  CHECK(details.raw_stats[0].min == -494382.8958072729);
  REQUIRE(details.heat_solves.size() == 4);
  CHECK(details.heat_solves[0].lu_fallback);
  CHECK(details.heat_solves[0].factorization == FactorizationKind::umfpack_lu);
  CHECK(details.heat_solves[0].fallback_reason == "cholmod_ldlt: backward error 1.02e-12 > 1e-12");
  CHECK(details.heat_solves[1].factorization == FactorizationKind::cholmod_ldlt);
  CHECK(details.has_heat_solves);
  CHECK(nlohmann::json(details).dump() == std::string(kRealBlob));
  CHECK(mean_negative_fraction(details) ==
        (0.5011194844910442 + 0.4943206640454347 + 0.4850644386194845 + 0.5) / 4);
}

TEST_CASE("DgmDetails: an entry from before the solves were recorded stays without them") {
  nlohmann::json old = nlohmann::json::parse(kRealBlob);
  old.erase("heat_solves");
  const DgmDetails details = old.get<DgmDetails>();
  CHECK_FALSE(details.has_heat_solves);
  CHECK(details.heat_solves.empty());
  CHECK(nlohmann::json(details).dump() == old.dump());
}

TEST_CASE("DgmDetails: a malformed blob is an error, not a default") {
  nlohmann::json blob = nlohmann::json::parse(kRealBlob);
  blob.erase("seeds");
  CHECK_THROWS(blob.get<DgmDetails>());
  blob = nlohmann::json::parse(kRealBlob);
  blob["heat_solves"][0]["factorization"] = "no_such_solver";
  CHECK_THROWS(blob.get<DgmDetails>());
}

TEST_CASE(
    "Workspace: the dgm_details blob it stores is the pre-DgmDetails format and reads back into DgmDetails") {
  TempDir dir;
  WorkspaceOptions options;
  options.cache_root = dir.path / "cache";
  options.data_root = dir.path / "data";
  Workspace workspace(options);
  const ShapeGeometry g = make_geometry(pr::test::icosphere(2));
  for (const DgmField field : {DgmField::implicit_heat, DgmField::graph_geodesic}) {
    CAPTURE(static_cast<int>(field));
    DescriptorSpec spec;
    spec.dgm().field = field;
    spec.dgm().seed_count = 8;
    workspace.raw_local_descriptor(g, spec);  // computes the descriptor and stores its details
    const auto blob = workspace.cache().load_blob("dgm_details", workspace.descriptor_key(g, spec));
    REQUIRE(blob.has_value());
    const DgmResult result = compute_dgm(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm());
    CHECK(*blob == legacy_blob(result).dump());
    const DgmDetails details = nlohmann::json::parse(*blob).get<DgmDetails>();
    CHECK(nlohmann::json(details).dump() == *blob);
    CHECK(details.seeds == result.seeds);
    CHECK(details.heat_solves.size() == (field == DgmField::implicit_heat ? result.scales.size() : 0));
  }
}
