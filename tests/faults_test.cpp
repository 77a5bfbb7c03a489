// Fault tests of the paper_repro program (run as a user runs it, as a child process): partial
// ground truth and side labels, one failing column, bad manifests at scale, a full disk, read-only
// inputs, a corrupted cache and a killed multi-table run. Each builds its inputs from the small
// built-in benchmark in a scratch folder.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "repro/cache.h"

namespace fs = std::filesystem;

namespace {

using pr::test::Outcome;
using pr::test::run;
using pr::test::slurp;

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(slurp(path)); }

bool shell(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()) == 0; }

// A fresh folder; mounts and read-only modes a previous run of the case left (if it crashed) are
// undone first.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / ("faults-" + name);
  std::ifstream mounts("/proc/mounts");
  std::string device, point, rest;
  while (mounts >> device >> point && std::getline(mounts, rest))
    if (point.rfind(dir.string() + "/", 0) == 0) shell("umount -l '" + point + "'");
  if (fs::exists(dir)) shell("chmod -R u+w '" + dir.string() + "'");
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// How LaTeX output spells a name with underscores.
std::string latex(std::string text) {
  for (std::size_t at = text.find('_'); at != std::string::npos; at = text.find('_', at + 2))
    text.insert(at, "\\");
  return text;
}

const std::string kSmall = "--synthetic-size small --quiet ";

std::size_t count_lines_with(const std::string& text, const std::string& needle) {
  std::istringstream lines(text);
  std::string line;
  std::size_t count = 0;
  while (std::getline(lines, line)) count += line.find(needle) != std::string::npos;
  return count;
}

// The small benchmark's views, generated once into a cache folder every case of this file shares
// (generation renames a finished folder into place, so concurrent cases never see half a view).
fs::path small_view(const std::string& view) {
  const fs::path shared = fs::path(PR_BINARY_DIR) / "test-scratch" / "faults-shared-cache";
  const auto find = [&]() -> std::optional<fs::path> {
    std::error_code ec;
    if (!fs::exists(shared / "synthetic", ec)) return std::nullopt;
    for (const auto& tag : fs::directory_iterator(shared / "synthetic"))
      if (fs::exists(tag.path() / view / ".complete")) return tag.path() / view;
    return std::nullopt;
  };
  if (auto found = find()) return *found;
  const Outcome generated = run(kSmall + "--cache-dir " + shared.string() + " --out " +
                                (shared / "out").string() + " table tab:datasets");
  REQUIRE_MESSAGE(generated.exit_code == 0, generated.output);
  const auto found = find();
  REQUIRE(found.has_value());
  return *found;
}

// A prepared dataset `name` under `data_root`: a copy of a small view, renamed; `edit` may change
// its manifest and files before the manifest is written back.
pr::Manifest copy_view(const std::string& view, const fs::path& data_root, const std::string& name,
                       const std::function<void(pr::Manifest&)>& edit = {}) {
  const fs::path folder = data_root / name;
  fs::create_directories(data_root);
  fs::copy(small_view(view), folder, fs::copy_options::recursive);
  pr::Manifest manifest = pr::read_manifest(folder / "manifest.yaml");
  manifest.name = name;
  if (edit) edit(manifest);
  pr::write_manifest(folder / "manifest.yaml", manifest);
  return pr::read_manifest(folder / "manifest.yaml");
}

std::vector<fs::path> entries_of(const fs::path& cache_dir, const std::string& stage) {
  std::vector<fs::path> entries;
  std::error_code ec;
  if (!fs::exists(cache_dir / "entries" / stage, ec)) return entries;
  for (const auto& entry : fs::recursive_directory_iterator(cache_dir / "entries" / stage))
    if (entry.is_regular_file() && entry.path().extension() == ".bin") entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());
  return entries;
}

std::size_t count_entries(const fs::path& cache_dir) {
  std::size_t count = 0;
  std::error_code ec;
  if (!fs::exists(cache_dir / "entries", ec)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache_dir / "entries", ec))
    count += entry.is_regular_file() && entry.path().extension() == ".bin";
  return count;
}

std::size_t count_temporaries(const fs::path& dir) {
  std::size_t count = 0;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec))
    count += entry.path().filename().string().find(".tmp.") != std::string::npos ||
             entry.path().filename().string().find(".staging-") != std::string::npos;
  return count;
}

// The rows of a run record's values for one column role.
const nlohmann::json& role_values(const nlohmann::json& record, const std::string& role) {
  REQUIRE_MESSAGE(record.at("values").contains(role), record.at("values").dump());
  return record.at("values").at(role);
}

bool is_root() { return ::geteuid() == 0; }

// A mount made by a test, undone when the test ends however it ends.
struct Mount {
  fs::path target;
  bool mounted = false;
  ~Mount() {
    if (mounted) std::system(("umount -l '" + target.string() + "' 2>/dev/null").c_str());
  }
};

// A read-only view of `source` at `target`: a read-only bind mount as root (root ignores file
// modes), else the modes of a copy. Returns false when neither can be made.
bool read_only_copy(const fs::path& source, const fs::path& target, Mount& mount) {
  fs::create_directories(target);
  if (is_root()) {
    if (!shell("mount --bind '" + source.string() + "' '" + target.string() + "'")) return false;
    mount.target = target;
    mount.mounted = true;
    return shell("mount -o remount,bind,ro '" + target.string() + "'");
  }
  fs::remove_all(target);
  fs::copy(source, target, fs::copy_options::recursive);
  return shell("chmod -R a-w '" + target.string() + "'");
}

// experiments/<module>.yaml with each `from` text replaced by `to`, written to dir/<module>.yaml
// (cut-down configs keep the slow tables to seconds; the rules under test do not depend on sizes).
fs::path edited_config(const fs::path& dir, const std::string& module,
                       const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = slurp(fs::path(PR_SOURCE_DIR) / "experiments" / (module + ".yaml"));
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, (module + ": " + from));
    text.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const fs::path path = dir / (module + ".yaml");
  std::ofstream(path) << text;
  return path;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Partial ground truth: pairs among shapes with ground truth, only vertices with an image count.

TEST_CASE(
    "partial ground truth: pairs among the shapes that have it, vertices without an image not evaluated, "
    "shares reported") {
  const fs::path dir = scratch("partial-gt");
  const fs::path data = dir / "data";
  // faust_part: 2 of 9 shapes without ground truth, and every even vertex of the others without an
  // image (identity ground truth, so the same vertices lack one on every shape).
  const std::set<std::string> without_gt = {"s00_p01", "s01_p01"};
  std::size_t vertices = 0;
  copy_view("synth_faust_reg", data, "faust_part", [&](pr::Manifest& m) {
    for (auto& shape : m.shapes) {
      if (without_gt.count(shape.id)) {
        fs::remove(m.folder / shape.correspondence_file);
        shape.correspondence_file.clear();
        continue;
      }
      std::vector<int> gt = pr::read_vertex_ints(m.folder / shape.correspondence_file, shape.vertices);
      for (std::size_t v = 0; v < gt.size(); v += 2) gt[v] = -1;
      pr::write_vertex_ints(m.folder / shape.correspondence_file, gt);
      vertices = gt.size();
    }
  });
  REQUIRE(vertices > 0);
  const double with_image =
      static_cast<double>(vertices / 2) / static_cast<double>(vertices);  // odd vertices
  const std::string common = kSmall + "--data-root " + data.string() + " --cache-dir " +
                             (dir / "cache").string() + " --out " + (dir / "out").string() + " ";

  const Outcome csas = run(common + "table tab:csas-extended --datasets faust_reg=faust_part");
  REQUIRE_MESSAGE(csas.exit_code == 0, csas.output);
  const nlohmann::json record = read_json(dir / "out" / "tables" / "tab_csas_extended.json");
  const nlohmann::json& gt = record.at("ground_truth").at("faust_part");
  CHECK(gt.at("shapes_with_ground_truth").get<int>() == 7);
  CHECK(gt.at("shapes").get<int>() == 9);
  CHECK(gt.at("evaluated_vertex_fraction").get<double>() == doctest::Approx(with_image).epsilon(1e-9));
  // No pair uses a shape without ground truth.
  REQUIRE(record.at("pairs_faust_reg").size() > 0);
  for (const auto& pair : record.at("pairs_faust_reg"))
    for (const auto& id : pair) CHECK_MESSAGE(without_gt.count(id.get<std::string>()) == 0, pair.dump());
  const std::string tex = slurp(dir / "out" / "tables" / "tab_csas_extended.tex");
  CHECK(tex.find("% faust_part: partial ground truth: 7 of 9 shapes have it") != std::string::npos);
  CHECK(tex.find("50.0% of the vertices have a ground-truth image") != std::string::npos);
  for (const auto& [row, entry] : role_values(record, "faust_reg").items()) {
    CAPTURE(row);
    const auto& reproduced = entry.at("reproduced");
    if (!reproduced.value("available", false)) continue;
    CHECK(std::isfinite(reproduced.at("csas_r2").get<double>()));
    CHECK(std::isfinite(reproduced.at("nn_accuracy").get<double>()));
  }

  // Seeds without an image move to the nearest vertex with one: the synchronised overlap stays 1.
  const fs::path sync_config = edited_config(dir / "configs", "tab_synchronized_seed_dgm",
                                             {{"spectrum: {count: 143", "spectrum: {count: 24"},
                                              {"k: 128 ", "k: 20 "},
                                              {"zoomout: {iterations: 15", "zoomout: {iterations: 4"},
                                              {"samples: 500", "samples: 200"}});
  const Outcome sync =
      run(common + "table tab:synchronized-seed-dgm --datasets faust_reg=faust_part --config " +
          sync_config.string());
  REQUIRE_MESSAGE(sync.exit_code == 0, sync.output);
  const nlohmann::json sync_record = read_json(dir / "out" / "tables" / "tab_synchronized_seed_dgm.json");
  const nlohmann::json& sync_gt = sync_record.at("ground_truth").at("faust_part");
  CHECK(sync_gt.at("evaluated_vertex_fraction").get<double>() == doctest::Approx(with_image).epsilon(1e-9));
  CHECK(sync_gt.at("seeds_moved_fraction").get<double>() > 0.0);
  CHECK(sync_gt.at("seeds_moved_fraction").get<double>() < 1.0);
  int synchronized_rows = 0;
  for (const auto& [row, entry] : role_values(sync_record, "faust_reg").items()) {
    if (row.find("/ synchronized") == std::string::npos) continue;
    CAPTURE(row);
    ++synchronized_rows;
    CHECK(entry.at("reproduced").at("overlap").get<double>() == doctest::Approx(1.0));
    CHECK(std::isfinite(entry.at("reproduced").at("pyfm_error").get<double>()));
  }
  CHECK(synchronized_rows > 0);
  CHECK(slurp(dir / "out" / "tables" / "tab_synchronized_seed_dgm.tex")
            .find("of the seeds had none and were moved") != std::string::npos);

  // A dataset without any ground truth is "n/a" with the reason, not a failure.
  copy_view("synth_faust_reg", data, "faust_nogt", [&](pr::Manifest& m) {
    for (auto& shape : m.shapes) shape.correspondence_file.clear();
  });
  const Outcome none = run(common + "table tab:csas-extended --datasets faust_reg=faust_nogt");
  REQUIRE_MESSAGE(none.exit_code == 0, none.output);
  const std::string none_tex = slurp(dir / "out" / "tables" / "tab_csas_extended.tex");
  CHECK(none_tex.find("n/a: faust\\_nogt: no ground truth to evaluate on") != std::string::npos);
  CHECK(read_json(dir / "out" / "tables" / "tab_csas_extended.json").at("not_applicable_columns").size() ==
        1);
}

// ---------------------------------------------------------------------------------------------
// Side labels: one rule for tab:symmetry-side and tab:mechanism-probes.

namespace {

// tab:mechanism-probes cut down to what the side-label rule touches (one sigma, two k, one random
// seed); `fallback` replaces its side_fallback block.
fs::path small_probes_config(const fs::path& dir, const std::string& fallback) {
  return edited_config(
      dir, "tab_mechanism_probes",
      {{"sigmas: [", "sigmas: [0.05]  # cut down; was ["},
       {"seed_counts: [", "seed_counts: [4, 8]  # cut down; was ["},
       {"random_seeds: [", "random_seeds: [13]  # cut down; was ["},
       {"  side_fallback:\n    axis: 0\n    margin_edges: 0.75\n", "  side_fallback: " + fallback + "\n"}});
}

}  // namespace

TEST_CASE(
    "side labels: tab:symmetry-side and tab:mechanism-probes follow one rule, and say n/a where there are "
    "none") {
  const fs::path dir = scratch("side-labels");
  const fs::path data = dir / "data";
  // faust_side: 3 of 9 shapes without a side file; faust_noside: none has one.
  const std::set<std::string> without_side = {"s00_p00", "s01_p00", "s02_p00"};
  copy_view("synth_faust_reg", data, "faust_side", [&](pr::Manifest& m) {
    for (auto& shape : m.shapes)
      if (without_side.count(shape.id)) {
        fs::remove(m.folder / shape.side_file);
        shape.side_file.clear();
      }
  });
  copy_view("synth_faust_reg", data, "faust_noside", [&](pr::Manifest& m) {
    for (auto& shape : m.shapes) shape.side_file.clear();
  });
  const std::string common = kSmall + "--data-root " + data.string() + " --cache-dir " +
                             (dir / "cache").string() + " --out " + (dir / "out").string() + " ";
  const fs::path probes = small_probes_config(dir, "{axis: 0, margin_edges: 0.75}");
  const fs::path probes_none = small_probes_config(dir / "none", "none");

  const auto side_record = [&](const std::string& module) {
    return read_json(dir / "out" / "tables" / (module + ".json")).at("side_labels_faust_reg");
  };
  // Partial side files: only the six shapes that have one, in both tables.
  Outcome side = run(common + "table tab:symmetry-side --datasets faust_reg=faust_side");
  REQUIRE_MESSAGE(side.exit_code == 0, side.output);
  const nlohmann::json symmetry = side_record("tab_symmetry_side");
  CHECK(symmetry.at("source") == "side_files");
  CHECK(symmetry.at("shapes_with_side_files").get<int>() == 6);
  CHECK(symmetry.at("shapes_used").get<int>() == 6);
  CHECK(slurp(dir / "out" / "tables" / "tab_symmetry_side.tex")
            .find("which 6 of 9 shapes have; only those 6") != std::string::npos);
  Outcome probe =
      run(common + "table tab:mechanism-probes --datasets faust_reg=faust_side --config " + probes.string());
  REQUIRE_MESSAGE(probe.exit_code == 0, probe.output);
  CHECK(side_record("tab_mechanism_probes") == symmetry);
  const nlohmann::json curve = read_json(dir / "out" / "tables" / "tab_mechanism_probes.json")
                                   .at("values")
                                   .at("faust_reg")
                                   .at("symmetry_seed_curve");
  CHECK(curve.at("reproduced").contains("euclidean_deterministic"));

  // No side file at all: the shared coordinate rule labels every shape, in both tables.
  side = run(common + "table tab:symmetry-side --datasets faust_reg=faust_noside");
  REQUIRE_MESSAGE(side.exit_code == 0, side.output);
  CHECK(side_record("tab_symmetry_side").at("source") == "coordinate_rule");
  CHECK(side_record("tab_symmetry_side").at("shapes_used").get<int>() == 9);
  probe = run(common + "table tab:mechanism-probes --datasets faust_reg=faust_noside --config " +
              probes.string());
  REQUIRE_MESSAGE(probe.exit_code == 0, probe.output);
  CHECK(side_record("tab_mechanism_probes") == side_record("tab_symmetry_side"));

  // No side file and no fallback: "n/a" with the reason, and the table still runs.
  probe = run(common + "table tab:mechanism-probes --datasets faust_reg=faust_noside --config " +
              probes_none.string());
  REQUIRE_MESSAGE(probe.exit_code == 0, probe.output);
  const std::string tex = slurp(dir / "out" / "tables" / "tab_mechanism_probes.tex");
  CHECK(tex.find("n/a: faust\\_noside: no side labels: no shape has a side/ file") != std::string::npos);
  CHECK(side_record("tab_mechanism_probes").at("source") == "none");
}

// ---------------------------------------------------------------------------------------------
// One failing column.

TEST_CASE(
    "one failing column: the other columns are written, the failed cells say why, the exit is non-zero") {
  const fs::path dir = scratch("failing-column");
  const fs::path data = dir / "data";
  copy_view("synth_faust_reg", data, "faust_ok");
  // tosca_badgt: malformed ground-truth files (found only when a pair reads one).
  copy_view("synth_tosca", data, "tosca_badgt", [&](pr::Manifest& m) {
    for (auto& shape : m.shapes) std::ofstream(m.folder / shape.correspondence_file) << "not a number\n";
  });
  // tosca_badmesh: one mesh that fails validation when it is loaded (its checksum updated to match).
  std::string bad_mesh;
  copy_view("synth_tosca", data, "tosca_badmesh", [&](pr::Manifest& m) {
    auto& shape = m.shapes[3];
    std::ofstream(m.mesh_path(shape)) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    shape.sha256 = pr::sha256_file(m.mesh_path(shape));
    bad_mesh = fs::path(shape.file).filename().string();
  });
  const std::string common =
      kSmall + "--data-root " + data.string() + " --cache-dir " + (dir / "cache").string() + " ";

  // Reference: the good column alone.
  for (const std::string table : {"tab:csas-extended", "tab:fair-vlad"}) {
    const Outcome reference = run(common + "--out " + (dir / "reference").string() + " table " + table +
                                  " --datasets faust_reg=faust_ok");
    REQUIRE_MESSAGE(reference.exit_code == 0, reference.output);
  }
  struct Case {
    std::string table, module, bad, detail;  // detail: what the failed cells and the error line say
  };
  // csas-extended has a row per dataset × method, fair-vlad a column per dataset.
  for (const Case& c :
       {Case{"tab:csas-extended", "tab_csas_extended", "tosca_badgt", "line 1: expected one integer"},
        Case{"tab:fair-vlad", "tab_fair_vlad", "tosca_badmesh", bad_mesh}}) {
    CAPTURE(c.table);
    const fs::path out = dir / ("out-" + c.module);
    const Outcome failed = run(common + "--out " + out.string() + " table " + c.table +
                               " --datasets faust_reg=faust_ok,tosca=" + c.bad);
    CHECK_MESSAGE(failed.exit_code == 1, failed.output);
    // One error line, naming the table, the column and the file.
    CHECK_MESSAGE(count_lines_with(failed.output, "error:") == 1, failed.output);
    CHECK(failed.output.find("error: " + c.table + ": column tosca (" + c.bad + ") failed: ") !=
          std::string::npos);
    CHECK(failed.output.find(c.detail) != std::string::npos);
    REQUIRE(fs::exists(out / "tables" / (c.module + ".tex")));
    const std::string tex = slurp(out / "tables" / (c.module + ".tex"));
    const std::size_t failed_cell = tex.find("failed: ");
    CHECK(failed_cell != std::string::npos);
    CHECK(tex.find(latex(c.detail), failed_cell) != std::string::npos);
    CHECK(tex.find("n/a") == std::string::npos);  // every cell of the failed column says why instead
    // The good column is exactly what it is on its own.
    const nlohmann::json record = read_json(out / "tables" / (c.module + ".json"));
    const nlohmann::json reference = read_json(dir / "reference" / "tables" / (c.module + ".json"));
    CHECK(role_values(record, "faust_reg") == role_values(reference, "faust_reg"));
    REQUIRE(record.at("failed_columns").size() == 1);
    CHECK(record.at("failed_columns")[0].at("name") == c.bad);
  }

  // Both columns bad: nothing to show, so the failure is the command's error and no table is written.
  const fs::path out = dir / "out-both";
  const Outcome both = run(common + "--out " + out.string() +
                           " table tab:csas-extended --datasets faust_reg=tosca_badmesh,tosca=tosca_badgt");
  CHECK_MESSAGE(both.exit_code == 1, both.output);
  CHECK_FALSE(fs::exists(out / "tables" / "tab_csas_extended.tex"));
}

// ---------------------------------------------------------------------------------------------
// Bad manifests at scale.

TEST_CASE(
    "a 10,000-shape manifest with a missing file, a wrong checksum and a directory: every problem reported, "
    "nothing computed until --skip-bad") {
  const fs::path dir = scratch("big-manifest");
  const fs::path folder = dir / "data" / "big";
  fs::create_directories(folder / "meshes");
  const std::string octahedron =
      "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  std::ofstream(folder / "octahedron.off") << octahedron;
  const std::string checksum = pr::sha256_file(folder / "octahedron.off");
  constexpr int kShapes = 10000, kMissing = 17, kMismatch = 4242, kDirectory = 9999;
  pr::Manifest manifest;
  manifest.name = "big";
  manifest.label_kind = "class";
  for (int i = 0; i < kShapes; ++i) {
    pr::ShapeEntry shape;
    shape.id = "shape_" + std::to_string(i);
    shape.file = "meshes/" + shape.id + ".off";
    shape.label = "c" + std::to_string(i % 10);
    shape.sha256 = checksum;
    shape.vertices = 6;
    shape.faces = 8;
    manifest.shapes.push_back(shape);
    const fs::path mesh = folder / shape.file;
    if (i == kMissing) continue;
    if (i == kDirectory)
      fs::create_directory(mesh);
    else if (i == kMismatch)
      std::ofstream(mesh) << octahedron << "# changed\n";
    else
      fs::create_hard_link(folder / "octahedron.off", mesh);  // 10,000 files without 10,000 copies
  }
  pr::write_manifest(folder / "manifest.yaml", manifest);
  const std::string common =
      "--data-root " + (dir / "data").string() + " --cache-dir " + (dir / "cache").string() + " ";
  const auto path_of = [&](int i) {
    return (folder / ("meshes/shape_" + std::to_string(i) + ".off")).string();
  };

  // A table that extracts descriptors: refused before anything is computed, each problem one line.
  const Outcome refused =
      run(common + "--quiet --out " + (dir / "out").string() + " table tab:native --datasets big");
  CHECK(refused.exit_code == 1);
  CHECK_MESSAGE(count_lines_with(refused.output, "error:") == 4, refused.output);
  CHECK(refused.output.find("error: " + path_of(kMissing) + ": mesh missing (shapes[17] 'shape_17'") !=
        std::string::npos);
  CHECK(refused.output.find("error: " + path_of(kMismatch) + ": checksum mismatch") != std::string::npos);
  CHECK(refused.output.find("error: " + path_of(kDirectory) + ": mesh is a directory") != std::string::npos);
  CHECK(refused.output.find(
            "3 of 10000 shapes are unusable (each reported above); fix them, or pass --skip-bad") !=
        std::string::npos);
  CHECK(count_entries(dir / "cache") == 0);
  CHECK_FALSE(fs::exists(dir / "out" / "tables" / "tab_native.tex"));

  // --skip-bad: the three are left out (each still named), the rest is used.
  const Outcome skipped =
      run(common + "--skip-bad --out " + (dir / "out").string() + " table tab:datasets --datasets big");
  REQUIRE_MESSAGE(skipped.exit_code == 0, skipped.output);
  CHECK(count_lines_with(skipped.output, "--skip-bad: leaving out") == 3);
  const nlohmann::json record = read_json(dir / "out" / "tables" / "tab_datasets.json");
  CHECK(record.at("datasets")[0].at("shapes").get<int>() == kShapes - 3);
  CHECK(record.at("datasets")[0].at("skipped_shapes").size() == 3);
  CHECK(slurp(dir / "out" / "tables" / "tab_datasets.tex").find("3 unusable shapes left out by --skip-bad") !=
        std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// A full disk.

TEST_CASE(
    "a cache on a full disk: one error line naming the path and 'no space', nothing half-written, a rerun "
    "with space completes") {
  if (!is_root()) {
    MESSAGE("skipped: mounting a small tmpfs needs root");
    return;
  }
  const fs::path dir = scratch("disk-full");
  const std::string data = "--data-root " + (dir / "data").string() + " ";
  const Outcome reference = run(kSmall + data + "--cache-dir " + (dir / "reference-cache").string() +
                                " --out " + (dir / "reference").string() + " table tab:native");
  REQUIRE_MESSAGE(reference.exit_code == 0, reference.output);

  const fs::path cache = dir / "cache";
  fs::create_directories(cache);
  Mount mount;
  if (!shell("mount -t tmpfs -o size=64m tmpfs '" + cache.string() + "'")) {
    MESSAGE("skipped: cannot mount a tmpfs here");
    return;
  }
  mount.target = cache;
  mount.mounted = true;
  // The benchmark fits; then the disk is made full but for 256 KiB, so the extraction runs out.
  const Outcome generate = run(kSmall + data + "--cache-dir " + cache.string() + " --out " +
                               (dir / "gen").string() + " table tab:datasets");
  REQUIRE_MESSAGE(generate.exit_code == 0, generate.output);
  REQUIRE(shell("mount -o remount,size=$(( $(du -sk '" + cache.string() + "' | cut -f1) + 256 ))k '" +
                cache.string() + "'"));
  const fs::path out = dir / "out";
  const Outcome full =
      run(kSmall + data + "--cache-dir " + cache.string() + " --out " + out.string() + " table tab:native");
  CHECK(full.exit_code == 1);
  CHECK_MESSAGE(count_lines_with(full.output, "error") == 1, full.output);
  CHECK_MESSAGE(full.output.find("error: " + (cache / "entries").string()) != std::string::npos, full.output);
  CHECK(full.output.find(": no space left on device") != std::string::npos);
  CHECK(count_temporaries(cache) == 0);  // no half-written entry
  CHECK_FALSE(fs::exists(out / "tables" / "tab_native.tex"));
  CHECK_FALSE(fs::exists(out / "tables" / "tab_native.json"));
  const Outcome verify = run("--cache-dir " + cache.string() + " cache verify");
  CHECK_MESSAGE(verify.output.find(" 0 corrupt, 0 temporary") != std::string::npos, verify.output);

  REQUIRE(shell("mount -o remount,size=256m '" + cache.string() + "'"));
  const Outcome rerun =
      run(kSmall + data + "--cache-dir " + cache.string() + " --out " + out.string() + " table tab:native");
  REQUIRE_MESSAGE(rerun.exit_code == 0, rerun.output);
  CHECK(slurp(out / "tables" / "tab_native.tex") == slurp(dir / "reference" / "tables" / "tab_native.tex"));
}

// ---------------------------------------------------------------------------------------------
// Read-only inputs.

TEST_CASE("read-only data root and experiments folder: the tables run and nothing writes there") {
  const fs::path dir = scratch("read-only");
  copy_view("synth_faust_reg", dir / "data-rw", "faust_reg");
  copy_view("synth_tosca", dir / "data-rw", "tosca");
  fs::copy(fs::path(PR_SOURCE_DIR) / "experiments", dir / "experiments-rw", fs::copy_options::recursive);
  Mount data_mount, experiments_mount;
  if (!read_only_copy(dir / "data-rw", dir / "data", data_mount) ||
      !read_only_copy(dir / "experiments-rw", dir / "experiments", experiments_mount)) {
    MESSAGE("skipped: cannot make a read-only copy here");
    return;
  }
  // The copies refuse writes, even for root.
  REQUIRE_FALSE(shell("touch '" + (dir / "data" / "probe").string() + "'"));
  REQUIRE_FALSE(shell("touch '" + (dir / "experiments" / "probe").string() + "'"));
  const std::string environment = "PAPER_REPRO_EXPERIMENTS='" + (dir / "experiments").string() + "' ";
  const std::string common = kSmall + "--data-root " + (dir / "data").string() + " --cache-dir " +
                             (dir / "cache").string() + " --out " + (dir / "out").string() + " ";
  // Manifests, meshes, ground truth (csas-extended) and side files (symmetry-side) are all read.
  for (const std::string table :
       {"tab:datasets", "tab:fair-vlad", "tab:csas-extended", "tab:symmetry-side"}) {
    CAPTURE(table);
    const Outcome outcome = run(common + "table " + table + " --datasets faust_reg,tosca", environment);
    CHECK_MESSAGE(outcome.exit_code == 0, outcome.output);
    CHECK(outcome.output.find("Read-only") == std::string::npos);
  }
  // The record names the read-only copies, so the tables really read them.
  const nlohmann::json record = read_json(dir / "out" / "tables" / "tab_fair_vlad.json");
  CHECK(record.at("config_path").get<std::string>().rfind((dir / "experiments").string(), 0) == 0);
  CHECK(record.at("datasets")[0].at("name") == "faust_reg");
  CHECK(record.at("datasets")[0].at("available") == true);
}

// ---------------------------------------------------------------------------------------------
// A corrupted cache.

TEST_CASE(
    "a flipped byte in a spectrum and a descriptor entry: both detected by checksum, recomputed, the table "
    "unchanged") {
  const fs::path dir = scratch("corrupt-cache");
  const std::string common = kSmall + "--threads 1 --data-root " + (dir / "data").string() + " --cache-dir " +
                             (dir / "cache").string() + " ";
  const Outcome first = run(common + "--out " + (dir / "out1").string() + " table tab:fair-vlad");
  REQUIRE_MESSAGE(first.exit_code == 0, first.output);

  // A descriptor entry of a spectral method, and the spectrum entry of the same shape (the only
  // spectrum with one row more than the descriptor has vertices).
  const auto rows_of = [](const fs::path& entry) {
    const std::string bytes = slurp(entry);
    std::uint64_t rows = 0;
    for (int i = 7; i >= 0; --i)
      rows = (rows << 8) | static_cast<unsigned char>(bytes[16 + i]);  // payload starts at 16
    return rows;
  };
  const auto spectra = entries_of(dir / "cache", "spectrum");
  fs::path descriptor, spectrum;
  for (const fs::path& candidate : entries_of(dir / "cache", "descriptor-hks")) {
    std::vector<fs::path> matching;
    for (const fs::path& s : spectra)
      if (rows_of(s) == rows_of(candidate) + 1) matching.push_back(s);
    if (matching.size() == 1) {
      descriptor = candidate;
      spectrum = matching.front();
      break;
    }
  }
  REQUIRE_MESSAGE(!descriptor.empty(), "no HKS descriptor with a unique vertex count");
  for (const fs::path& entry : {descriptor, spectrum}) {
    std::fstream file(entry, std::ios::in | std::ios::out | std::ios::binary);
    const auto size = static_cast<std::streamoff>(fs::file_size(entry));
    file.seekg(size / 2);
    char byte = 0;
    file.read(&byte, 1);
    byte = static_cast<char>(byte ^ 0x10);
    file.seekp(size / 2);
    file.write(&byte, 1);
  }

  // The table's later stages (codebook, projection, codes + scores) are cached too, so a plain rerun
  // would never open the flipped entries: remove those, and the rerun must read both.
  for (const std::string stage : {"codebook", "pca-basis", "retrieval"})
    fs::remove_all(dir / "cache" / "entries" / stage);

  // Not --quiet: the warnings are what is checked.
  const Outcome second =
      run("--synthetic-size small --threads 1 --data-root " + (dir / "data").string() + " --cache-dir " +
          (dir / "cache").string() + " --out " + (dir / "out2").string() + " table tab:fair-vlad");
  REQUIRE_MESSAGE(second.exit_code == 0, second.output);
  CHECK_MESSAGE(count_lines_with(second.output, "is corrupt (checksum mismatch); recomputing") == 2,
                second.output);
  CHECK(count_lines_with(second.output,
                         "cache entry " + descriptor.string() + " is corrupt (checksum mismatch)") == 1);
  CHECK(count_lines_with(second.output,
                         "cache entry " + spectrum.string() + " is corrupt (checksum mismatch)") == 1);
  CHECK(slurp(dir / "out2" / "tables" / "tab_fair_vlad.tex") ==
        slurp(dir / "out1" / "tables" / "tab_fair_vlad.tex"));
  const nlohmann::json cache = read_json(dir / "out2" / "tables" / "tab_fair_vlad.json").at("cache");
  CHECK(cache.at("descriptor-hks").at("corrupt").get<int>() == 1);
  CHECK(cache.at("spectrum").at("corrupt").get<int>() == 1);
  const Outcome verify = run("--cache-dir " + (dir / "cache").string() + " cache verify");
  CHECK_MESSAGE(verify.exit_code == 0, verify.output);
  CHECK(verify.output.find(" 0 corrupt") != std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// A run of several tables killed twice, then resumed.

namespace {

pid_t spawn(const std::vector<std::string>& arguments) {
  std::vector<std::string> copies = arguments;
  std::vector<char*> argv;
  std::string program = PR_CLI_PATH;
  argv.push_back(program.data());
  for (std::string& argument : copies) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execv(PR_CLI_PATH, argv.data());
    _exit(127);
  }
  return child;
}

// Runs until `ready()` holds, then SIGKILL. False if the run ended first.
bool kill_when(const std::vector<std::string>& arguments, const std::function<bool()>& ready) {
  const pid_t child = spawn(arguments);
  int status = 0;
  while (!ready()) {
    if (waitpid(child, &status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(child, SIGKILL);
  waitpid(child, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

}  // namespace

TEST_CASE(
    "fig:native-fair (which runs tab:native and tab:fair-vlad) killed after its first table and "
    "mid-extraction resumes to the same outputs") {
  const fs::path dir = scratch("kill-resume");
  const std::string data = "--data-root " + (dir / "data").string() + " ";
  const Outcome reference = run(kSmall + data + "--cache-dir " + (dir / "reference-cache").string() +
                                " --out " + (dir / "reference").string() + " figure fig:native-fair");
  REQUIRE_MESSAGE(reference.exit_code == 0, reference.output);
  const std::size_t all_entries = count_entries(dir / "reference-cache");

  const fs::path cache = dir / "cache", out = dir / "out";
  const std::vector<std::string> arguments = {
      "--synthetic-size", "small", "--quiet",    "--data-root", (dir / "data").string(), "--cache-dir",
      cache.string(),     "--out", out.string(), "figure",      "fig:native-fair"};
  // Random kill points (the seed is printed; PR_FAULT_SEED=N replays it), placed by the run's progress in
  // cache entries rather than by wall time, so a fast or a loaded machine kills at the same stage.
  const char* replay = std::getenv("PR_FAULT_SEED");
  const auto seed = replay
                        ? static_cast<unsigned>(std::stoul(replay))
                        : static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count());
  std::mt19937 random(seed);
  // First kill: mid-extraction of the first table, after a random number of cache entries.
  const std::size_t entries = static_cast<std::size_t>(std::uniform_int_distribution<int>(5, 30)(random));
  REQUIRE(kill_when(arguments, [&] { return count_entries(cache) >= entries; }));
  CHECK_FALSE(fs::exists(out / "tables" / "tab_native.tex"));
  // Second kill: once the resumed run has written its first table and then made between 10 % and
  // 60 % of the entries the second table still needs.
  const double fraction = std::uniform_real_distribution<double>(0.1, 0.6)(random);
  std::optional<std::size_t> at_first_table, kill_at;
  const bool killed_twice = kill_when(arguments, [&] {
    if (!at_first_table && fs::exists(out / "tables" / "tab_native.tex")) {
      at_first_table = count_entries(cache);
      const std::size_t remaining = all_entries > *at_first_table ? all_entries - *at_first_table : 0;
      kill_at = *at_first_table + std::max<std::size_t>(1, static_cast<std::size_t>(fraction * remaining));
    }
    return kill_at && count_entries(cache) >= *kill_at;
  });
  MESSAGE("seed ", seed, ": killed after ", entries, " cache entries, then at ", kill_at.value_or(0),
          " entries (first table at ", at_first_table.value_or(0), "; ", count_entries(cache), " of ",
          all_entries, " entries)");
  REQUIRE(killed_twice);

  const Outcome resumed = run(kSmall + data + "--cache-dir " + cache.string() + " --out " + out.string() +
                              " figure fig:native-fair");
  REQUIRE_MESSAGE(resumed.exit_code == 0, resumed.output);
  for (const std::string file :
       {"tables/tab_native.tex", "tables/tab_fair_vlad.tex", "figures/fig_native_fair.csv"}) {
    CAPTURE(file);
    REQUIRE(fs::exists(out / file));
    CHECK(slurp(out / file) == slurp(dir / "reference" / file));
  }
  const Outcome verify = run("--cache-dir " + cache.string() + " cache verify");
  CHECK_MESSAGE(verify.exit_code == 0, verify.output);
  CHECK_MESSAGE(
      verify.output.find(std::to_string(all_entries) + " entries ok, 0 corrupt") != std::string::npos,
      verify.output);
}
