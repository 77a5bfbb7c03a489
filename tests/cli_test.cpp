// End-to-end tests of the paper_repro program: it is run as a user runs it, as a child process.
#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

Outcome run(const std::string& arguments) {
  const std::string command = std::string(PR_CLI_PATH) + " " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) outcome.output += buffer.data();
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Small synthetic benchmark so the end-to-end runs take seconds, not minutes.
const std::string kSmall = "--synthetic-size small --quiet ";

}  // namespace

TEST_CASE("list shows all 33 tables and 5 figures with their status") {
  const Outcome out = run("list");
  CHECK(out.exit_code == 0);
  CHECK(out.output.find("33 tables, 5 figures") != std::string::npos);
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

TEST_CASE("a missing dataset is a clear error naming the dataset") {
  const fs::path dir = scratch("missing-dataset");
  const Outcome out = run(kSmall + "--data-root " + (dir / "data").string() + " --cache-dir " + (dir / "cache").string() +
                          " --out " + (dir / "out").string() + " table tab:fair-vlad --datasets faust_reg,tosca");
  // Absent datasets leave their columns as n/a with a note, never crash.
  CHECK(out.exit_code == 0);
  const std::string tex = slurp(dir / "out" / "tables" / "tab_fair_vlad.tex");
  CHECK(tex.find("faust_reg: not available") != std::string::npos);
  CHECK(tex.find("n/a") != std::string::npos);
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
  const Outcome out = run(kSmall + "--cache-dir " + (dir / "cache").string() + " --out " + (dir / "out").string() +
                          " table tab:fair-vlad --config " + config.string());
  CHECK(out.exit_code == 2);
  CHECK(out.output.find("broken.yaml") != std::string::npos);
  CHECK(out.output.find("clustres") != std::string::npos);
  CHECK(out.output.find("clusters") != std::string::npos);  // the suggestion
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

TEST_CASE("cite prints BibTeX for the software and the paper") {
  const Outcome out = run("cite");
  CHECK(out.exit_code == 0);
  CHECK(out.output.find("@software{paper_repro") != std::string::npos);
  CHECK(out.output.find("Diffused Geodesic Moments") != std::string::npos);
  CHECK(out.output.find("Du, Zhicheng") != std::string::npos);
}
