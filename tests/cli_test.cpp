// End-to-end tests of the paper_repro program: it is run as a user runs it, as a child process.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "cli_support.h"
#include "mesh/io.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

using pr::test::Outcome;
using pr::test::run;
using pr::test::slurp;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Small synthetic benchmark so the end-to-end runs take seconds, not minutes.
const std::string kSmall = "--synthetic-size small --quiet ";

std::size_t count_entries(const fs::path& cache_dir) {
  std::size_t count = 0;
  std::error_code ec;
  if (!fs::exists(cache_dir / "entries", ec)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache_dir / "entries", ec))
    if (entry.is_regular_file() && entry.path().extension() == ".bin") ++count;
  return count;
}

// Starts paper_repro with `arguments` (no shell) in the background, its output going to `log`.
pid_t spawn(const std::vector<std::string>& arguments, const fs::path& log = "/dev/null") {
  std::vector<char*> argv;
  std::string program = PR_CLI_PATH;
  argv.push_back(program.data());
  std::vector<std::string> copies = arguments;
  for (std::string& argument : copies) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::freopen(log.c_str(), "w", stdout);
    dup2(fileno(stdout), fileno(stderr));
    execv(PR_CLI_PATH, argv.data());
    _exit(127);
  }
  return child;
}

int exit_code_of(pid_t child) {
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t count_descriptor_entries(const fs::path& cache_dir) {
  std::size_t count = 0;
  for (const auto& stage : fs::directory_iterator(cache_dir / "entries"))
    if (stage.path().filename().string().rfind("descriptor-", 0) == 0)
      for (const auto& entry : fs::recursive_directory_iterator(stage.path()))
        count += entry.is_regular_file() && entry.path().extension() == ".bin";
  return count;
}

// Starts paper_repro with `arguments`, waits until its cache holds `entries` entries, then kills it
// with SIGKILL: the interruption a user's Ctrl-\ or a scheduler's time limit makes.
// Returns false if the run ended on its own first.
bool run_and_kill(const std::vector<std::string>& arguments, const fs::path& cache_dir, std::size_t entries) {
  const pid_t child = spawn(arguments);
  while (true) {
    int status = 0;
    if (waitpid(child, &status, WNOHANG) == child) return false;
    if (count_entries(cache_dir) >= entries) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

}  // namespace

TEST_CASE("list shows all 33 tables and 5 figures with their status") {
  const Outcome out = run("list");
  CHECK(out.exit_code == 0);
  CHECK(out.output.find("33 tables, 5 figures; 38 implemented, 0 not yet; plus 1 project table") !=
        std::string::npos);
  CHECK(out.output.find("tab:conventions") != std::string::npos);
  CHECK(out.output.find("tab:fair-vlad") != std::string::npos);
  CHECK(out.output.find("fig:protocol-audit") != std::string::npos);
  CHECK(out.output.find("implemented") != std::string::npos);
}

TEST_CASE("an unknown table label fails with close matches and a non-zero exit") {
  const Outcome out = run("table tab:fair-vald");
  CHECK(out.exit_code != 0);
  CHECK(out.output.find("unknown table label 'tab:fair-vald'") != std::string::npos);
  CHECK(out.output.find("tab:fair-vlad") != std::string::npos);
  const Outcome figure = run("figure tab:fair-vlad");
  CHECK(figure.exit_code != 0);
  CHECK(figure.output.find("unknown figure label") != std::string::npos);
}

TEST_CASE(
    "a dataset named by --datasets that is not prepared is an error, while the config's absent defaults "
    "print n/a") {
  const fs::path dir = scratch("missing-dataset");
  // Global options after the subcommand (the order users type), as well as before it.
  const std::string roots = " --synthetic-size small --quiet --data-root " + (dir / "data").string() +
                            " --cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string();
  const Outcome named = run("table tab:fair-vlad --datasets faust_reg,tosca" + roots);
  CHECK(named.exit_code != 0);
  CHECK(named.output.find("--datasets faust_reg: dataset 'faust_reg' is not prepared") != std::string::npos);
  CHECK(named.output.find("paper_repro data prepare faust-reg --raw") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "tables" / "tab_fair_vlad.tex"));
  const Outcome imported_name = run("table tab:fair-vlad --datasets mine" + roots);
  CHECK(imported_name.exit_code != 0);
  CHECK(imported_name.output.find("paper_repro data import mine --dir") != std::string::npos);
  // tab:datasets' config lists kids, shrec20b and scape, none prepared here: n/a rows, exit 0.
  const Outcome defaults = run("table tab:datasets" + roots);
  REQUIRE_MESSAGE(defaults.exit_code == 0, defaults.output);
  const std::string tex = slurp(dir / "out" / "tables" / "tab_datasets.tex");
  CHECK(tex.find("kids: not available") != std::string::npos);
  CHECK(tex.find("n/a") != std::string::npos);
  // Every run record counts what the libraries logged through glog (nothing went to the terminal).
  const nlohmann::json record = nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_datasets.json"));
  CHECK(record.at("library_log").at("warnings").is_number_integer());
  CHECK(record.at("library_log").at("messages").is_array());
}

TEST_CASE("global options are accepted before and after the subcommand") {
  const fs::path dir = scratch("global-options");
  for (const std::string& arguments : {"--data-root " + (dir / "d").string() + " data status",
                                       "data status --data-root " + (dir / "d").string()}) {
    const Outcome out = run(arguments);
    CHECK_MESSAGE(out.exit_code == 0, out.output);
    CHECK(out.output.find("data root: " + (dir / "d").string()) != std::string::npos);
  }
  for (const std::string& arguments : {"--cache-dir " + (dir / "c").string() + " cache info",
                                       "cache info --cache-dir " + (dir / "c").string()}) {
    const Outcome out = run(arguments);
    CHECK_MESSAGE(out.exit_code == 0, out.output);
    CHECK(out.output.find("cache: " + (dir / "c" / "entries").string()) != std::string::npos);
  }
  // --out, --threads, --no-cache and --quiet after a subcommand's positional arguments.
  const fs::path mesh = pr::test::cgal_mesh("pig.off");
  const Outcome described =
      run("describe " + mesh.string() + " --descriptor hks --out " + (dir / "npy").string() +
          " --cache-dir " + (dir / "cache").string() + " --no-cache --threads 1 --quiet");
  REQUIRE_MESSAGE(described.exit_code == 0, described.output);
  CHECK(fs::exists(dir / "npy" / "pig.hks.npy"));
  CHECK(count_entries(dir / "cache") == 0);
  CHECK(described.output.find("[describe") == std::string::npos);  // no progress line under --quiet
  const Outcome unknown = run("data status --bogus");
  CHECK(unknown.exit_code != 0);
  CHECK(unknown.output.find("--bogus") != std::string::npos);
}

TEST_CASE("a malformed config key gives a message naming the file and key") {
  const fs::path dir = scratch("bad-config");
  const std::string source = slurp(fs::path(PR_SOURCE_DIR) / "experiments" / "tab_fair_vlad.yaml");
  std::string broken = source;
  const auto at = broken.find("clusters: 16");
  REQUIRE(at != std::string::npos);
  broken.replace(at, 12, "clustres: 16");
  const fs::path config = dir / "broken.yaml";
  std::ofstream(config) << broken;
  const Outcome out = run(kSmall + "--cache-dir " + (dir / "cache").string() + " --out " +
                          (dir / "out").string() + " table tab:fair-vlad --config " + config.string());
  CHECK(out.exit_code == 2);
  CHECK(out.output.find("broken.yaml") != std::string::npos);
  CHECK(out.output.find("clustres") != std::string::npos);
  CHECK(out.output.find("clusters") != std::string::npos);                // the suggestion
  CHECK_FALSE(fs::exists(dir / "out" / "tables" / "tab_fair_vlad.tex"));  // nothing half-written
}

TEST_CASE("tab:fair-vlad is byte-identical across runs, thread counts and a warm cache") {
  const fs::path dir = scratch("determinism");
  const std::string common = kSmall + "--data-root " + (dir / "data").string() + " ";
  const Outcome one = run(common + "--threads 1 --cache-dir " + (dir / "cache1").string() + " --out " +
                          (dir / "out1").string() + " table tab:fair-vlad");
  REQUIRE_MESSAGE(one.exit_code == 0, one.output);
  const Outcome two = run(common + "--threads 2 --cache-dir " + (dir / "cache2").string() + " --out " +
                          (dir / "out2").string() + " table tab:fair-vlad");
  REQUIRE_MESSAGE(two.exit_code == 0, two.output);
  const Outcome warm = run(common + "--threads 2 --cache-dir " + (dir / "cache2").string() + " --out " +
                           (dir / "out3").string() + " table tab:fair-vlad");
  REQUIRE_MESSAGE(warm.exit_code == 0, warm.output);
  const std::string tex1 = slurp(dir / "out1" / "tables" / "tab_fair_vlad.tex");
  CHECK(tex1.find("\\begin{tabular}") != std::string::npos);
  CHECK(tex1.find("synthetic stand-in") != std::string::npos);
  CHECK(tex1 == slurp(dir / "out2" / "tables" / "tab_fair_vlad.tex"));
  CHECK(tex1 == slurp(dir / "out3" / "tables" / "tab_fair_vlad.tex"));
  // The run record sits beside the table and says where its numbers came from.
  const std::string record = slurp(dir / "out3" / "tables" / "tab_fair_vlad.json");
  CHECK(record.find("\"config_sha256\"") != std::string::npos);
  CHECK(record.find("\"cache\"") != std::string::npos);
  CHECK(record.find("\"hits\"") != std::string::npos);
}

TEST_CASE("a run killed mid-way resumes with no corrupt cache entry and the same table") {
  const fs::path dir = scratch("resume");
  const std::string data = "--data-root " + (dir / "data").string() + " ";
  const Outcome reference = run(kSmall + data + "--cache-dir " + (dir / "reference-cache").string() +
                                " --out " + (dir / "reference-out").string() + " table tab:native");
  REQUIRE_MESSAGE(reference.exit_code == 0, reference.output);
  const std::size_t all_entries = count_entries(dir / "reference-cache");
  REQUIRE(all_entries > 40);

  // Killed once about a third of the entries are written, while descriptors are being extracted.
  const fs::path cache = dir / "cache";
  const bool killed =
      run_and_kill({"--synthetic-size", "small", "--quiet", "--data-root", (dir / "data").string(),
                    "--cache-dir", cache.string(), "--out", (dir / "out").string(), "table", "tab:native"},
                   cache, all_entries / 3);
  REQUIRE(killed);
  const std::size_t entries_at_kill = count_entries(cache);
  CHECK(entries_at_kill < all_entries);
  CHECK_FALSE(fs::exists(dir / "out" / "tables" / "tab_native.tex"));  // no table from a killed run

  // Every entry the killed run left is whole, and the next run finishes the job from them.
  const Outcome check = run("--cache-dir " + cache.string() + " cache verify");
  CHECK_MESSAGE(check.exit_code == 0, check.output);
  CHECK(check.output.find(" 0 corrupt") != std::string::npos);
  const Outcome resumed = run(kSmall + data + "--cache-dir " + cache.string() + " --out " +
                              (dir / "out").string() + " table tab:native");
  REQUIRE_MESSAGE(resumed.exit_code == 0, resumed.output);
  CHECK(slurp(dir / "out" / "tables" / "tab_native.tex") ==
        slurp(dir / "reference-out" / "tables" / "tab_native.tex"));
  // Same entries as the uninterrupted run: none lost, none duplicated, none corrupt, no debris.
  CHECK(count_entries(cache) == all_entries);
  const Outcome final_check = run("--cache-dir " + cache.string() + " cache verify");
  CHECK(final_check.output.find(std::to_string(all_entries) + " entries ok, 0 corrupt, 0 temporary") !=
        std::string::npos);
  for (const auto& entry : fs::recursive_directory_iterator(cache))
    CHECK_MESSAGE(entry.path().filename().string().find(".tmp.") == std::string::npos, entry.path().string());
}

TEST_CASE(
    "three concurrent shards fill one cache with every extraction once, and the final run assembles the same "
    "table") {
  const fs::path dir = scratch("shards");
  const std::string data = "--data-root " + (dir / "data").string() + " ";
  const Outcome reference = run(kSmall + data + "--cache-dir " + (dir / "reference-cache").string() +
                                " --out " + (dir / "reference-out").string() + " table tab:native");
  REQUIRE_MESSAGE(reference.exit_code == 0, reference.output);
  const std::size_t descriptors = count_descriptor_entries(dir / "reference-cache");
  REQUIRE(descriptors > 30);

  // Three processes at once on one cache (they also generate the benchmark into it at once).
  const fs::path cache = dir / "cache";
  std::vector<pid_t> shards;
  for (int i = 0; i < 3; ++i)
    shards.push_back(spawn({"--synthetic-size", "small", "--quiet", "--data-root", (dir / "data").string(),
                            "--cache-dir", cache.string(), "--out", (dir / "out").string(), "table",
                            "tab:native", "--shard", std::to_string(i) + "/3"},
                           dir / ("shard" + std::to_string(i) + ".log")));
  std::size_t computed = 0;
  for (int i = 0; i < 3; ++i) {
    const int exit_code = exit_code_of(shards[static_cast<std::size_t>(i)]);
    const std::string log = slurp(dir / ("shard" + std::to_string(i) + ".log"));
    CHECK_MESSAGE(exit_code == 0, log);
    const std::string done = "shard " + std::to_string(i) + "/3: done, ";
    const std::size_t at = log.find(done);
    REQUIRE_MESSAGE(at != std::string::npos, log);
    const std::size_t share = std::stoul(log.substr(at + done.size()));
    CHECK(share > 0);
    computed += share;
  }
  // Every descriptor was extracted by exactly one shard, and no shard kept a table or a stand-in.
  CHECK(computed == descriptors);
  CHECK(count_descriptor_entries(cache) == descriptors);
  CHECK_FALSE(fs::exists(dir / "out" / "tables"));
  CHECK((!fs::exists(cache / "shard-outputs") || fs::is_empty(cache / "shard-outputs")));
  const Outcome check = run("--cache-dir " + cache.string() + " cache verify");
  CHECK_MESSAGE(check.output.find(" 0 corrupt, 0 temporary") != std::string::npos, check.output);

  // The final, unsharded run extracts nothing and writes the reference table byte for byte.
  const Outcome final_run = run(kSmall + data + "--cache-dir " + cache.string() + " --out " +
                                (dir / "out").string() + " table tab:native");
  REQUIRE_MESSAGE(final_run.exit_code == 0, final_run.output);
  CHECK(slurp(dir / "out" / "tables" / "tab_native.tex") ==
        slurp(dir / "reference-out" / "tables" / "tab_native.tex"));
  const nlohmann::json record = nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_native.json"));
  for (const auto& [stage, stats] : record["cache"].items())
    if (stage.rfind("descriptor-", 0) == 0) CHECK_MESSAGE(stats["computed"].get<int>() == 0, stage);
  CHECK(count_entries(cache) == count_entries(dir / "reference-cache"));

  const Outcome bad = run("table tab:native --shard 3/3");
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("--shard '3/3': expected i/n with 0 <= i < n") != std::string::npos);
}

TEST_CASE("cache verify removes temporary files of writers that no longer run, and keeps a live writer's") {
  const fs::path dir = scratch("orphans");
  const fs::path shard = dir / "cache" / "entries" / "spectrum" / "ab";
  fs::create_directories(shard);
  // A pid far above any this machine hands out stands for a killed writer; our own pid for a live one.
  std::ofstream(shard / "abcd.bin.tmp.2147483000.0") << "half";
  const std::string live = "abce.bin.tmp." + std::to_string(getpid()) + ".0";
  std::ofstream(shard / live) << "in progress";
  const Outcome out = run("--cache-dir " + (dir / "cache").string() + " cache verify");
  CHECK_MESSAGE(out.exit_code == 0, out.output);
  CHECK(out.output.find("0 entries ok, 0 corrupt, 1 temporary files of interrupted runs removed") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(shard / "abcd.bin.tmp.2147483000.0"));
  CHECK(fs::exists(shard / live));
}

TEST_CASE("paper assembles the paper with the generated tables, which compile in its own preamble") {
  const fs::path dir = scratch("paper");
  const std::string common = kSmall + "--data-root " + (dir / "data").string() + " --cache-dir " +
                             (dir / "cache").string() + " --out " + (dir / "out").string() + " ";
  // A text-cell table with paragraph columns and a numeric one; both define the \best/\second macros.
  for (const char* label : {"tab:positioning", "tab:datasets"}) {
    const Outcome table = run(common + "table " + label);
    REQUIRE_MESSAGE(table.exit_code == 0, table.output);
  }
  const bool have_latexmk = std::system("command -v latexmk > /dev/null 2>&1") == 0;
  const Outcome paper = run(common + "paper --no-run" + (have_latexmk ? "" : " --no-compile"));
  REQUIRE_MESSAGE(paper.exit_code == 0, paper.output);
  CHECK(paper.output.find("(2 regenerated, 36 as published") != std::string::npos);
  const std::string tex = slurp(dir / "out" / "paper" / "paper.tex");
  CHECK(tex.find("\\input{../tables/tab_positioning.tex}") != std::string::npos);
  CHECK(tex.find("\\input{../tables/tab_datasets.tex}") != std::string::npos);
  CHECK(tex.find("\\usepackage{booktabs,array,microtype}") != std::string::npos);  // the paper's own preamble
  if (have_latexmk) {
    CHECK(fs::file_size(dir / "out" / "paper" / "paper.pdf") > 10000);
  } else {
    MESSAGE(
        "latexmk not installed: the assembled paper was not compiled (scripts/setup-debian.sh installs it)");
  }
  const Outcome missing = run(common + "paper --no-run --paper " + (dir / "nope.tex").string());
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("nope.tex: paper source not found") != std::string::npos);
}

TEST_CASE("cite prints BibTeX for the software and the paper") {
  const Outcome out = run("cite");
  CHECK(out.exit_code == 0);
  CHECK(out.output.find("@software{paper_repro") != std::string::npos);
  CHECK(out.output.find("Diffused Geodesic Moments") != std::string::npos);
  CHECK(out.output.find("Du, Zhicheng") != std::string::npos);
}

namespace {

// Writes an ASCII OFF ellipsoid (octahedron subdivided once) stretched along x.
void write_ellipsoid_off(const fs::path& path, double stretch, double wobble) {
  std::vector<std::array<double, 3>> v = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                          {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < 3; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      std::array<double, 3> m{};
      double n = 0;
      for (int c = 0; c < 3; ++c) n += std::pow((m[c] = 0.5 * (v[a][c] + v[b][c])), 2);
      for (int c = 0; c < 3; ++c) m[c] /= std::sqrt(n);
      v.push_back(m);
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : f) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    f = next;
  }
  std::ofstream out(path);
  out << "OFF\n" << v.size() << " " << f.size() << " 0\n";
  for (std::size_t i = 0; i < v.size(); ++i)
    out << v[i][0] * stretch * (1 + wobble * std::sin(7.0 * i)) << " " << v[i][1] << " " << v[i][2] << "\n";
  for (const auto& t : f) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

}  // namespace

TEST_CASE("data import + a table on the imported dataset, end to end") {
  const fs::path dir = scratch("import");
  fs::create_directories(dir / "raw");
  for (int i = 0; i < 4; ++i) {
    write_ellipsoid_off(dir / "raw" / ("round_" + std::to_string(i) + ".off"), 1.0, 0.01 * i);
    write_ellipsoid_off(dir / "raw" / ("long_" + std::to_string(i) + ".off"), 2.0, 0.01 * i);
  }
  const std::string roots = "--quiet --data-root " + (dir / "data").string() + " --cache-dir " +
                            (dir / "cache").string() + " --out " + (dir / "out").string() + " ";
  const Outcome imported =
      run(roots + "data import toy --dir " + (dir / "raw").string() + " --label-regex '^([a-z]+)_[0-9]+$'");
  REQUIRE_MESSAGE(imported.exit_code == 0, imported.output);
  CHECK(fs::exists(dir / "data" / "toy" / "manifest.yaml"));
  const Outcome status = run(roots + "data status");
  CHECK(status.output.find("faust_reg") != std::string::npos);
  const Outcome table = run(roots + "table tab:native --datasets toy");
  REQUIRE_MESSAGE(table.exit_code == 0, table.output);
  const std::string tex = slurp(dir / "out" / "tables" / "tab_native.tex");
  CHECK(tex.find("toy: prepared dataset") != std::string::npos);
  CHECK(tex.find("toy") != std::string::npos);
}

TEST_CASE("bad meshes and missing downloads fail with the file and the reason") {
  const fs::path dir = scratch("bad-input");
  fs::create_directories(dir / "raw");
  std::ofstream(dir / "raw" / "bad_0.off") << "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
  const std::string roots = "--quiet --data-root " + (dir / "data").string() + " ";
  const Outcome nan =
      run(roots + "data import broken --dir " + (dir / "raw").string() + " --label-regex '^(bad)'");
  CHECK(nan.exit_code != 0);
  CHECK(nan.output.find("bad_0.off") != std::string::npos);
  CHECK(nan.output.find("non-finite") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "data" / "broken" / "manifest.yaml"));

  std::ofstream(dir / "raw" / "bad_0.off", std::ios::trunc)
      << "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n3 0 1 2\n3 0 1 3\n3 0 1 4\n";
  const Outcome manifold =
      run(roots + "data import broken --dir " + (dir / "raw").string() + " --label-regex '^(bad)'");
  CHECK(manifold.exit_code != 0);
  CHECK(manifold.output.find("non-manifold edge") != std::string::npos);

  const Outcome missing = run(roots + "data prepare faust-reg --raw " + (dir / "nowhere").string());
  CHECK(missing.exit_code != 0);
  CHECK(missing.output.find("nowhere") != std::string::npos);
  const Outcome unknown = run(roots + "data prepare kidz --raw " + (dir / "raw").string());
  CHECK(unknown.exit_code != 0);
  CHECK(unknown.output.find("kidz") != std::string::npos);
}

TEST_CASE("tab:heat-response-diagnostics separates the two signs of L in Eq. 1") {
  const fs::path dir = scratch("heat-response");
  const Outcome out = run(kSmall + "--cache-dir " + (dir / "cache").string() + " --out " +
                          (dir / "out").string() + " table tab:heat-response-diagnostics");
  REQUIRE_MESSAGE(out.exit_code == 0, out.output);
  const auto record =
      nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_heat_response_diagnostics.json"));
  for (const std::string role : {"faust_reg", "tosca"}) {
    const auto& paper = record["values"][role]["M - tL (paper)"]["reproduced"];
    const auto& written = record["values"][role]["M + tL (as written)"]["reproduced"];
    // The indefinite system gives the paper's "roughly half negative" responses; the SPD one almost none.
    CHECK(paper["mean_negative_fraction"].get<double>() > 0.3);
    CHECK(paper["min_response"].get<double>() < -100.0);
    CHECK(written["mean_negative_fraction"].get<double>() < 0.01);
  }
}

TEST_CASE("fig:field-channels renders seed fields and moment channels to PDF and PNG") {
  const fs::path dir = scratch("field-channels");
  const Outcome out = run(kSmall + "--cache-dir " + (dir / "cache").string() + " --out " +
                          (dir / "out").string() + " figure fig:field-channels");
  REQUIRE_MESSAGE(out.exit_code == 0, out.output);
  const fs::path figures = dir / "out" / "figures";
  REQUIRE(fs::exists(figures / "fig_field_channels.json"));
  const auto record = nlohmann::json::parse(slurp(figures / "fig_field_channels.json"));
  const auto& values = record["values"];
  // The config's layout: 3 seeds × 2 scales of single fields, then 6 moments × 2 scales, 6 columns.
  REQUIRE(values["panels"].size() == 18);
  CHECK(values["seeds_shown"].size() == 3);
  CHECK(values["scales_shown"] == nlohmann::json::array({0.01, 0.15}));
  CHECK(values["grid"]["columns"] == 6);
  CHECK(values["grid"]["rows"] == 3);
  // Seed fields and the mean/variance channels vary over the mesh (a blank render would hide a
  // broken field); only a channel that is constant in value may render flat, and then says so.
  for (const auto& panel : values["panels"]) {
    CAPTURE(panel["title"].get<std::string>());
    const bool flat = panel["display_range"][0] == panel["display_range"][1];
    CHECK(panel["flat"].get<bool>() == flat);
    if (panel["kind"] == "seed_field" || panel.value("moment", "") == "mean" ||
        panel.value("moment", "") == "variance")
      CHECK_FALSE(flat);
    CHECK((panel["title"].get<std::string>().find("constant)") != std::string::npos) == flat);
  }
  // Single-seed fields differ between seeds (they are seed-conditioned, not one diagonal signature).
  CHECK(values["panels"][0]["mean"].get<double>() !=
        doctest::Approx(values["panels"][1]["mean"].get<double>()));

  const std::string pdf = slurp(figures / "fig_field_channels.pdf");
  CHECK(pdf.rfind("%PDF-", 0) == 0);
  const std::string png = slurp(figures / "fig_field_channels.png");
  REQUIRE(png.size() > 33);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(png.compare(12, 4, "IHDR") == 0);
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  // The PNG is the recorded panel grid: at least 6 × 220 by 3 × 330 pixels of renders.
  CHECK(be32(16) == values["grid"]["width"].get<unsigned>());
  CHECK(be32(20) == values["grid"]["height"].get<unsigned>());
  CHECK(be32(16) >= 6u * 220u);
  CHECK(be32(20) >= 3u * 330u);
  CHECK(png.size() > 20000);  // 18 shaded renders, not an empty page
}

TEST_CASE(
    "verify reports synthetic cells without passing them, and --strict fails on a cell beyond its "
    "tolerance") {
  const fs::path out = scratch("cli-verify");
  const std::string common =
      kSmall + "--cache-dir " + (out / "cache").string() + " --out " + (out / "results").string();
  // A table without a record is run first; its published cells on synthetic columns are listed, none passes.
  Outcome first = run(common + " verify tab:ph-diagnostic --strict --md " + (out / "verify.md").string());
  CHECK_MESSAGE(first.exit_code == 0, first.output);
  CHECK(first.output.find("0 pass, 0 fail, 0 missing") != std::string::npos);
  CHECK(first.output.find("synthetic (built-in synthetic benchmark") != std::string::npos);
  CHECK(fs::exists(out / "results" / "tables" / "tab_ph_diagnostic.json"));
  CHECK(slurp(out / "verify.md").find("| `tab:ph-diagnostic` | 0 | 0 | 0 | 0 | 12 | 0 | 0 |") !=
        std::string::npos);
  // Values planted on the synthetic column (published_on names it) are compared; one off by more
  // than the tolerance fails under --strict only.
  const fs::path record = out / "results" / "tables" / "tab_ph_diagnostic.json";
  nlohmann::json json = nlohmann::json::parse(slurp(record));
  const auto& reproduced = json["values"]["faust_reg"]["total_persistence"]["reproduced"];
  json["published"] = {{"faust_reg",
                        {{"total_persistence",
                          {{"mean_t0.01", reproduced["mean_t0.01"].get<double>() + 0.5},
                           {"mean_t0.15", reproduced["mean_t0.15"].get<double>() + 0.01}}}}}};
  json["published_on"] = {{"faust_reg", "synth_faust_reg"}};
  std::ofstream(record) << json.dump();
  const Outcome lenient = run(common + " verify tab:ph-diagnostic --no-run");
  CHECK(lenient.exit_code == 0);
  CHECK(lenient.output.find("1 pass, 1 fail") != std::string::npos);
  CHECK(run(common + " verify tab:ph-diagnostic --no-run --strict").exit_code == 1);
  // The README's summary keeps the counts and only the compared, missing and stand-in cells.
  CHECK(run(common + " verify tab:ph-diagnostic --no-run --md-summary " + (out / "summary.md").string())
            .exit_code == 0);
  const std::string summary = slurp(out / "summary.md");
  CHECK(summary.find("| `tab:ph-diagnostic` | 1 | 1 | 0 |") != std::string::npos);
  CHECK(summary.find("mean_t0.01") != std::string::npos);
  CHECK(summary.find("| synthetic: ") == std::string::npos);
  CHECK(slurp(out / "verify.md").find("| synthetic: ") != std::string::npos);
  // A label without a record under --no-run is missing, and --strict fails on it.
  const Outcome missing = run(common + " verify tab:native --no-run --strict");
  CHECK(missing.exit_code == 1);
  CHECK(missing.output.find("tab:native: no run record") != std::string::npos);
}

namespace {

// tab_fair_vlad.yaml with its `published:` block replaced by the values of a run record and a
// `published_on` naming the datasets they were planted on (the one case a synthetic column is compared).
std::string planted_config(const nlohmann::json& record, const std::vector<std::string>& roles) {
  std::string text = slurp(fs::path(PR_SOURCE_DIR) / "experiments" / "tab_fair_vlad.yaml");
  const std::size_t published = text.find("\npublished:");
  const std::size_t tolerance = text.find("\ntolerance:");
  REQUIRE(published != std::string::npos);
  REQUIRE(tolerance != std::string::npos);
  nlohmann::json values = nlohmann::json::object(), on = nlohmann::json::object();
  for (const std::string& role : roles) {
    for (const auto& [row, entry] : record["values"][role].items())
      values[role][row] = {{"map", entry["reproduced"]["map"]}, {"top1", entry["reproduced"]["top1"]}};
    on[role] = record["values"][role]["DGM"]["dataset"];
  }
  return text.substr(0, published) + "\npublished: " + values.dump() + "\npublished_on: " + on.dump() +
         text.substr(tolerance);
}

// A 2-D float32 .npy as written by `describe` (NaN allowed, unlike the library's feature reader).
struct Npy {
  long rows = 0, cols = 0;
  std::vector<float> values;  // C order
};
Npy read_npy_f32(const fs::path& path) {
  const std::string bytes = slurp(path);
  REQUIRE(bytes.size() > 10);
  REQUIRE(bytes.substr(1, 5) == "NUMPY");
  const std::size_t header_length =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  const std::string header = bytes.substr(10, header_length);
  REQUIRE(header.find("'descr': '<f4'") != std::string::npos);
  REQUIRE(header.find("'fortran_order': False") != std::string::npos);
  Npy npy;
  REQUIRE(std::sscanf(header.c_str() + header.find("'shape': (") + 10, "%ld, %ld", &npy.rows, &npy.cols) ==
          2);
  npy.values.resize(static_cast<std::size_t>(npy.rows * npy.cols));
  REQUIRE(bytes.size() == 10 + header_length + 4 * npy.values.size());
  std::memcpy(npy.values.data(), bytes.data() + 10 + header_length, 4 * npy.values.size());
  return npy;
}

std::string error_line(const std::string& output) {
  const auto at = output.find("paper_repro: error: ");
  if (at == std::string::npos) return "";
  return output.substr(at, output.find('\n', at) - at);
}

}  // namespace

TEST_CASE(
    "table --set replaces a key of the table's YAML or of descriptors.yaml, and says so in the record") {
  const fs::path dir = scratch("cli-set");
  const std::string common =
      kSmall + "--cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string();
  const fs::path json = dir / "out" / "tables" / "tab_fair_vlad.json";
  REQUIRE(run(common + " table tab:fair-vlad").exit_code == 0);
  const nlohmann::json base = nlohmann::json::parse(slurp(json));
  const Outcome set =
      run(common +
          " table tab:fair-vlad --set descriptors:hks.grid=fixed --set 'aggregation.normalization=[l2]'");
  REQUIRE_MESSAGE(set.exit_code == 0, set.output);
  const nlohmann::json changed = nlohmann::json::parse(slurp(json));
  CHECK(changed["overrides"].size() == 2);
  CHECK(changed["config_sha256"] != base["config_sha256"]);
  CHECK(changed["aggregation"]["normalization"] == nlohmann::json::array({"l2"}));
  CHECK(changed["methods"][1]["descriptor"]["grid"] == "fixed");
  CHECK(changed["values"]["faust_reg"]["HKS"]["reproduced"]["map"] !=
        base["values"]["faust_reg"]["HKS"]["reproduced"]["map"]);
  CHECK(slurp(dir / "out" / "tables" / "tab_fair_vlad.tex").find("% override: descriptors:hks.grid=fixed") !=
        std::string::npos);
  // A path that does not exist is a one-line error naming the override.
  const Outcome bad = run(common + " table tab:fair-vlad --set aggregaton.clusters=8");
  CHECK(bad.exit_code != 0);
  CHECK(bad.output.find("override aggregaton.clusters=8") != std::string::npos);
  CHECK(bad.output.find("no key 'aggregaton'") != std::string::npos);
}

TEST_CASE(
    "verify --strict fails when a published dataset is left out of the run, and passes on planted values") {
  const fs::path dir = scratch("cli-verify-left-out");
  const std::string common =
      kSmall + "--cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string();
  REQUIRE(run(common + " table tab:fair-vlad").exit_code == 0);
  const nlohmann::json record = nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_fair_vlad.json"));
  std::ofstream(dir / "planted.yaml") << planted_config(record, {"faust_reg", "tosca"});
  const std::string planted = " --config " + (dir / "planted.yaml").string();
  REQUIRE(run(common + " table tab:fair-vlad" + planted).exit_code == 0);
  const Outcome all = run(common + " verify tab:fair-vlad --no-run --strict");
  CHECK_MESSAGE(all.exit_code == 0, all.output);
  CHECK(all.output.find("16 pass, 0 fail, 0 missing") != std::string::npos);
  // The tosca column left out: its published cells are missing, and --strict fails on them.
  REQUIRE(run(common + " table tab:fair-vlad --datasets faust_reg=synth_faust_reg" + planted).exit_code == 0);
  const Outcome left_out = run(common + " verify tab:fair-vlad --no-run --strict");
  CHECK(left_out.exit_code == 1);
  CHECK(left_out.output.find("8 pass, 0 fail, 8 missing") != std::string::npos);
  CHECK(left_out.output.find("no tosca column in this run (dataset left out)") != std::string::npos);
}

TEST_CASE(
    "a column filled by role=other is a stand-in, never a pass, even when it matches the published value") {
  const fs::path dir = scratch("cli-stand-in");
  fs::create_directories(dir / "raw");
  for (int i = 0; i < 4; ++i) {
    write_ellipsoid_off(dir / "raw" / ("round_" + std::to_string(i) + ".off"), 1.0, 0.01 * i);
    write_ellipsoid_off(dir / "raw" / ("long_" + std::to_string(i) + ".off"), 2.0, 0.01 * i);
  }
  const std::string common = "--quiet --data-root " + (dir / "data").string() + " --cache-dir " +
                             (dir / "cache").string() + " --out " + (dir / "out").string();
  REQUIRE(
      run(common + " data import mine --dir " + (dir / "raw").string() + " --label-regex '^([a-z]+)_[0-9]+$'")
          .exit_code == 0);
  REQUIRE(run(common + " table tab:fair-vlad --datasets faust_reg=mine").exit_code == 0);
  nlohmann::json record = nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_fair_vlad.json"));
  // Publish exactly what `mine` gives, without naming it in published_on: still only a stand-in.
  std::string config = planted_config(record, {"faust_reg"});
  config.replace(config.find("\npublished_on:"),
                 config.find('\n', config.find("\npublished_on:") + 1) - config.find("\npublished_on:"), "");
  std::ofstream(dir / "published.yaml") << config;
  REQUIRE(run(common + " table tab:fair-vlad --datasets faust_reg=mine --config " +
              (dir / "published.yaml").string())
              .exit_code == 0);
  const Outcome verified = run(common + " verify tab:fair-vlad --no-run");
  CHECK(verified.exit_code == 0);
  CHECK(verified.output.find("0 pass, 0 fail, 0 missing, 8 stand-in") != std::string::npos);
  CHECK(verified.output.find("stand-in (mine for faust_reg, within tolerance)") != std::string::npos);
}

TEST_CASE(
    "explain finds a planted convention set as the joint fit and reports the defaults as not matching") {
  const fs::path dir = scratch("cli-explain");
  const std::string common =
      kSmall + "--cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string();
  // On the built-in benchmark with the paper's configs there is nothing to explain.
  const Outcome nothing = run(common + " explain tab:fair-vlad");
  REQUIRE_MESSAGE(nothing.exit_code == 0, nothing.output);
  CHECK(nothing.output.find("nothing to explain") != std::string::npos);
  // S*: two non-default HKS conventions. Its values, planted as "published" on the synthetic columns.
  REQUIRE(
      run(common + " table tab:fair-vlad --set descriptors:hks.grid=fixed --set descriptors:hks.scaled=false")
          .exit_code == 0);
  const nlohmann::json planted_record =
      nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_fair_vlad.json"));
  std::ofstream(dir / "planted.yaml") << planted_config(planted_record, {"faust_reg", "tosca"});
  // A small space: three HKS conventions (8 combinations) and a DGM one that must stay at its default.
  std::ofstream(dir / "space.yaml") << R"(search: {exhaustive_limit: 32}
tables: [tab:fair-vlad]
methods:
  HKS: {tab:fair-vlad: {rows: [HKS]}}
  DGM: {tab:fair-vlad: {rows: [DGM]}}
conventions:
  - name: hks_grid
    methods: [HKS]
    values:
      - {name: pyfm, set: {"descriptors:hks.grid": pyfm}}
      - {name: fixed, set: {"descriptors:hks.grid": fixed}}
  - name: hks_scaling
    methods: [HKS]
    values:
      - {name: scaled, set: {"descriptors:hks.scaled": true}}
      - {name: unscaled, set: {"descriptors:hks.scaled": false}}
  - name: hks_zero_mode
    methods: [HKS]
    values:
      - {name: kept, set: {"descriptors:hks.keep_zero_mode": true}}
      - {name: dropped, set: {"descriptors:hks.keep_zero_mode": false}}
  - name: vlad_normalization
    methods: [DGM]
    values:
      - {name: ssr_intra_l2, set: {"aggregation.normalization": [signed_sqrt, intra_l2, l2]}}
      - {name: l2, set: {"aggregation.normalization": [l2]}}
)";
  const Outcome explained =
      run(common + " explain tab:fair-vlad --conventions " + (dir / "space.yaml").string() +
          " --config tab:fair-vlad=" + (dir / "planted.yaml").string() + " --md " +
          (dir / "explain.md").string());
  REQUIRE_MESSAGE(explained.exit_code == 0, explained.output);
  const nlohmann::json report = nlohmann::json::parse(slurp(dir / "out" / "tables" / "tab_explain.json"));
  const nlohmann::json& hks = report["joint"]["HKS"];
  const nlohmann::json planted = {
      {"hks_grid", "fixed"}, {"hks_scaling", "unscaled"}, {"hks_zero_mode", "kept"}};
  CAPTURE(hks.dump());
  // The joint fit is S* or a set with identical values: every HKS cell reproduced exactly.
  CHECK(hks["cells_total"] == 4);
  CHECK(hks["cells_within"] == 4);
  CHECK(hks["distance"].get<double>() < 1e-9);
  bool found = hks["conventions"] == planted;
  for (const auto& tie : hks["equal_scoring"]) found = found || tie == planted;
  CHECK(found);
  CHECK(hks["exhaustive"] == true);
  CHECK(hks["evaluations"] == 8);
  // The defaults do not match the planted values.
  CHECK(hks["default"]["cells_within"].get<int>() < 4);
  // DGM was planted at its defaults: reproduced, and its fit keeps them.
  CHECK(report["joint"]["DGM"]["cells_within"] == 4);
  CHECK(report["joint"]["DGM"]["conventions"]["vlad_normalization"] == "ssr_intra_l2");
  int explained_cells = 0;
  for (const auto& cell : report["cells"]) {
    for (const char* key :
         {"label", "dataset", "row", "key", "published", "reproduced", "tolerance", "status", "nearest"})
      CHECK(cell.contains(key));
    if (cell["row"] == "HKS" && cell["status"] == "FAIL") {
      ++explained_cells;
      CHECK(cell["explanation"] == "explained_jointly");
      CHECK(cell["nearest"]["within_tolerance"] == true);
      CHECK(std::abs(cell["nearest"]["delta"].get<double>()) < 1e-9);
    }
    if (cell["row"] == "DGM") CHECK(cell["explanation"] == "reproduced");
  }
  CHECK(explained_cells > 0);
  CHECK(fs::exists(dir / "out" / "tables" / "tab_explain.tex"));
  CHECK(slurp(dir / "explain.md").find("| HKS | 4 / 4 |") != std::string::npos);
  // verify now says, per cell, what explained it.
  REQUIRE(run(common + " table tab:fair-vlad --config " + (dir / "planted.yaml").string()).exit_code == 0);
  const Outcome verified = run(common + " verify tab:fair-vlad --no-run");
  CHECK(verified.output.find("explained by {hks_grid=fixed") != std::string::npos);
  CHECK(verified.output.find("[reproduced]") != std::string::npos);
}

TEST_CASE(
    "describe writes float32 rows in the file's vertex order, NaN rows for removed vertices, a sidecar, and "
    "uses the cache") {
  const fs::path dir = scratch("describe");
  const pr::TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh("elk.off"));
  pr::write_off(dir / "elk.off", mesh);
  // The same surface with an unreferenced vertex in front: validation removes it, rows shift by one.
  pr::TriMesh padded;
  padded.V.resize(mesh.num_vertices() + 1, 3);
  padded.V.row(0) << 5, 5, 5;
  padded.V.bottomRows(mesh.num_vertices()) = mesh.V;
  padded.F = mesh.F.array() + 1;
  pr::write_off(dir / "padded.off", padded);
  const std::string roots = " --cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string();
  const Outcome first = run("describe " + (dir / "elk.off").string() + " " + (dir / "padded.off").string() +
                            " --descriptor hks" + roots);
  REQUIRE_MESSAGE(first.exit_code == 0, first.output);
  CHECK(first.output.find("[describe hks] 2/2 meshes") != std::string::npos);  // progress with counts
  CHECK(first.output.find("[describe hks] " + (dir / "padded.off").string() + ": " +
                          std::to_string(mesh.num_vertices()) + " vertices") != std::string::npos);
  const Npy clean = read_npy_f32(dir / "out" / "elk.hks.npy");
  const Npy shifted = read_npy_f32(dir / "out" / "padded.hks.npy");
  CHECK(clean.rows == mesh.num_vertices());
  CHECK(clean.cols == 24);
  REQUIRE(shifted.rows == clean.rows + 1);
  REQUIRE(shifted.cols == clean.cols);
  for (long c = 0; c < shifted.cols; ++c) CHECK(std::isnan(shifted.values[static_cast<std::size_t>(c)]));
  CHECK(std::equal(clean.values.begin(), clean.values.end(), shifted.values.begin() + shifted.cols));
  const nlohmann::json sidecar = nlohmann::json::parse(slurp(dir / "out" / "padded.hks.json"));
  CHECK(sidecar["mesh"]["removed_vertices"] == nlohmann::json::array({0}));
  CHECK(sidecar["mesh"]["vertices_in_file"] == mesh.num_vertices() + 1);
  CHECK(sidecar["output"]["dtype"] == "<f4");
  CHECK(sidecar["descriptor"]["settings"]["family"] == "hks");
  CHECK(sidecar["descriptor"]["settings"]["grid"] == "pyfm");  // descriptors.yaml's convention
  // Both files are one processed mesh: the first computes the cache entry, the second reads it.
  const nlohmann::json clean_sidecar = nlohmann::json::parse(slurp(dir / "out" / "elk.hks.json"));
  CHECK(clean_sidecar["cache"]["state"] == "computed and stored");
  CHECK(sidecar["cache"]["state"] == "hit");
  CHECK(clean_sidecar["cache"]["key"] == sidecar["cache"]["key"]);
  const Outcome again = run("describe " + (dir / "elk.off").string() + " --descriptor hks --quiet" + roots);
  REQUIRE(again.exit_code == 0);
  CHECK(again.output.find("cache hit") != std::string::npos);
  // --set goes through the YAML parser: a typo names the key and the closest one.
  const Outcome typo =
      run("describe " + (dir / "elk.off").string() + " --set hks.gird=fixed --quiet" + roots);
  CHECK(typo.exit_code == 2);
  const Outcome unknown_key =
      run("describe " + (dir / "elk.off").string() + " --descriptor hks --set gird=fixed" + roots);
  CHECK(unknown_key.exit_code == 2);
  CHECK(unknown_key.output.find("'gird'") != std::string::npos);
  CHECK(unknown_key.output.find("grid") != std::string::npos);
  const Outcome fitted =
      run("describe " + (dir / "elk.off").string() + " --set normalization=dataset" + roots);
  CHECK(fitted.exit_code == 2);
  CHECK(fitted.output.find("fitted on a dataset") != std::string::npos);
}

TEST_CASE("describe rejects a bad mesh with the same one-line error as data import, writing nothing") {
  const fs::path dir = scratch("describe-bad");
  fs::create_directories(dir / "raw");
  std::ofstream(dir / "raw" / "bad_0.off") << "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
  const Outcome imported =
      run("--quiet --data-root " + (dir / "data").string() + " data import broken --dir " +
          (dir / "raw").string() + " --label-regex '^(bad)'");
  const Outcome described =
      run("describe " + (dir / "raw" / "bad_0.off").string() + " --out " + (dir / "out").string());
  CHECK(imported.exit_code != 0);
  CHECK(described.exit_code == imported.exit_code);
  CHECK(error_line(described.output).find("bad_0.off") != std::string::npos);
  CHECK(error_line(described.output).find("non-finite") != std::string::npos);
  CHECK(error_line(described.output) == error_line(imported.output));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE(
    "match maps a vertex-shuffled copy back to the permutation, target to source, and scores it against "
    "--gt") {
  const fs::path dir = scratch("match");
  const pr::TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh("elk.off"));
  std::vector<int> perm(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(perm.begin(), perm.end(), 0);
  std::uint64_t state = 12345;  // a fixed shuffle (Fisher-Yates with a small LCG)
  for (std::size_t i = perm.size(); i-- > 1;) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(perm[i], perm[(state >> 33) % (i + 1)]);
  }
  pr::write_off(dir / "elk.off", mesh);
  pr::write_off(dir / "shuffled.off",
                pr::test::permuted_mesh(mesh, perm));  // new vertex t = old vertex perm[t]
  {
    std::ofstream gt(dir / "gt.txt");
    for (int p : perm) gt << p << "\n";
  }
  const Outcome out = run("match " + (dir / "elk.off").string() + " " + (dir / "shuffled.off").string() +
                          " --gt " + (dir / "gt.txt").string() + " --zoomout 20:40 --out " +
                          (dir / "map.txt").string() + " --cache-dir " + (dir / "cache").string());
  REQUIRE_MESSAGE(out.exit_code == 0, out.output);
  CHECK(out.output.find("[match: ZoomOut] 20/20 iterations") != std::string::npos);  // progress with counts
  CHECK(out.output.find("Logging before InitGoogleLogging") == std::string::npos);
  std::ifstream in(dir / "map.txt");
  std::vector<int> map;
  for (int v; in >> v;) map.push_back(v);
  REQUIRE(map.size() == perm.size());
  std::size_t recovered = 0;
  for (std::size_t t = 0; t < map.size(); ++t) recovered += map[t] == perm[t];
  CHECK(static_cast<double>(recovered) > 0.99 * static_cast<double>(map.size()));
  const nlohmann::json record = nlohmann::json::parse(slurp(dir / "map.json"));
  CHECK(record["evaluation"]["hit_at_10_percent"].get<double>() > 0.99);
  CHECK(record["evaluation"]["mean_geodesic_error"].get<double>() < 0.01);
  CHECK(record["evaluation"]["evaluated_target_vertices"] == 500);
  CHECK(record["protocol"]["fit"]["k"] == 20);
  CHECK(record["protocol"]["zoomout"]["iterations"] == 20);
  CHECK(out.output.find("hit@10%") != std::string::npos);
  // ZoomOut must start from the fitted map.
  const Outcome mismatch = run("match " + (dir / "elk.off").string() + " " + (dir / "shuffled.off").string() +
                               " --k 30 --zoomout 35:60 --out " + (dir / "x.txt").string());
  CHECK(mismatch.exit_code == 2);
  CHECK(mismatch.output.find("K0 must be 30") != std::string::npos);
}
