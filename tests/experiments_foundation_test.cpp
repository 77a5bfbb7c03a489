// Tests of tab:foundation-probe on the small built-in benchmark: the table completes with the
// DINOv2 row "not available" when no feature files exist; with per-vertex .npy files in the
// documented place the row gets numbers (here the normal-lift features saved under the DINOv2
// name, so the row must equal the normal-lift row); a malformed file is an error, not a row.
#include <doctest/doctest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "experiments.h"
#include "experiments_support.h"
#include "lift/npy.h"

using namespace pr;
using namespace pr::test;

TEST_CASE(
    "tab:foundation-probe: DINOv2 row not available without files, equal to the normal lift with them") {
  register_paper_experiments();
  const fs::path root = scratch("foundation-probe");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto values = run_and_read("tab:foundation-probe", options, workspace);
  const std::string tex = read_text(options.output_dir / "tables" / "tab_foundation_probe.tex");
  const auto& faust = values.at("faust_reg");
  CHECK(faust.at("DINOv2-small lift").at("reproduced").at("status") ==
        "not available: needs DINOv2 features");
  CHECK(tex.find("not available: needs DINOv2 features") != std::string::npos);
  // Pooled dims: 3 statistics per local channel (WKS 24, GMSD-HKS 6, DGM 24, rendered normals 3).
  CHECK(faust.at("WKS").at("reproduced").at("dim") == 72);
  CHECK(faust.at("GMSD-HKS").at("reproduced").at("dim") == 18);
  CHECK(faust.at("DGM").at("reproduced").at("dim") == 72);
  const auto& normal = faust.at("normal lift").at("reproduced");
  CHECK(normal.at("dim") == 9);
  CHECK(normal.at("seen_vertex_fraction").get<double>() > 0.5);
  CHECK(normal.at("seen_vertex_fraction").get<double>() <= 1.0);
  for (const std::string method : {"WKS", "DGM", "GMSD-HKS", "normal lift"}) {
    const double map = faust.at(method).at("reproduced").at("map").get<double>();
    CHECK(map > 0);
    CHECK(map <= 1);
  }

  // Per-vertex features in the documented layout: the normal lift, written as float64 .npy.
  const Manifest& dataset = workspace.dataset("synth_faust_reg");
  const DescriptorSpec normals = spec_from_yaml("family: lift\nfeatures: normals\n");
  for (std::size_t i = 0; i < dataset.shapes.size(); ++i)
    write_npy_matrix(external_feature_path(dataset.folder, "dinov2_small", dataset.shapes[i].id),
                     workspace.raw_local_descriptor(dataset, i, normals));
  const auto with_files = run_and_read("tab:foundation-probe", options, workspace);
  const auto& dino = with_files.at("faust_reg").at("DINOv2-small lift").at("reproduced");
  CHECK(dino.at("map").get<double>() == normal.at("map").get<double>());
  CHECK(dino.at("top1").get<double>() == normal.at("top1").get<double>());
  CHECK(dino.at("dim") == 9);

  // A file with the wrong vertex count is a dataset error naming the file, not a quiet row.
  const fs::path broken = external_feature_path(dataset.folder, "dinov2_small", dataset.shapes[1].id);
  write_npy_matrix(broken, Mat::Ones(5, 384), true);
  CHECK_THROWS_WITH_AS(run_and_read("tab:foundation-probe", options, workspace),
                       doctest::Contains(broken.filename().string().c_str()), DatasetError);
}
