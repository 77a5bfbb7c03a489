#include <doctest/doctest.h>
#include <matio.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/fs.h"
#include "core/parallel.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "data/prepare.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using pr::DatasetError;
using pr::Manifest;
using pr::TriMesh;

namespace {

// A fresh folder per test case under the build tree, removed afterwards.
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const std::string& name) {
    static int counter = 0;
    path = fs::path(PR_BINARY_DIR) / ("data_test_tmp_" + std::to_string(::getpid())) /
           (name + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
    fs::remove(path.parent_path(), ec);  // only succeeds once the last test's folder is gone
  }
};

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void write_ascii_ply(const fs::path& path, const TriMesh& mesh) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(mesh.num_vertices()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(mesh.num_faces()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < mesh.num_vertices(); ++i)
    s += number(mesh.V(i, 0)) + " " + number(mesh.V(i, 1)) + " " + number(mesh.V(i, 2)) + "\n";
  for (int f = 0; f < mesh.num_faces(); ++f)
    s += "3 " + std::to_string(mesh.F(f, 0)) + " " + std::to_string(mesh.F(f, 1)) + " " +
         std::to_string(mesh.F(f, 2)) + "\n";
  write_text(path, s);
}

void write_obj(const fs::path& path, const TriMesh& mesh) {
  std::string s;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    s += "v " + number(mesh.V(i, 0)) + " " + number(mesh.V(i, 1)) + " " + number(mesh.V(i, 2)) + "\n";
  for (int f = 0; f < mesh.num_faces(); ++f)
    s += "f " + std::to_string(mesh.F(f, 0) + 1) + " " + std::to_string(mesh.F(f, 1) + 1) + " " +
         std::to_string(mesh.F(f, 2) + 1) + "\n";
  write_text(path, s);
}

void write_tosca_ascii(const fs::path& dir, const std::string& stem, const TriMesh& mesh) {
  std::string vert, tri;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    vert += number(mesh.V(i, 0)) + " " + number(mesh.V(i, 1)) + " " + number(mesh.V(i, 2)) + "\n";
  for (int f = 0; f < mesh.num_faces(); ++f)  // 1-based, as in the TOSCA release
    tri += std::to_string(mesh.F(f, 0) + 1) + " " + std::to_string(mesh.F(f, 1) + 1) + " " +
           std::to_string(mesh.F(f, 2) + 1) + "\n";
  write_text(dir / (stem + ".vert"), vert);
  write_text(dir / (stem + ".tri"), tri);
}

// The TOSCA .mat layout: struct `surface` with X, Y, Z (n×1 double) and TRIV (m×3, 1-based double).
void write_tosca_mat(const fs::path& path, const TriMesh& mesh) {
  fs::create_directories(path.parent_path());
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  const char* fields[] = {"X", "Y", "Z", "TRIV"};
  size_t struct_dims[2] = {1, 1};
  matvar_t* surface = Mat_VarCreateStruct("surface", 2, struct_dims, fields, 4);
  REQUIRE(surface != nullptr);
  const std::size_t n = static_cast<std::size_t>(mesh.num_vertices());
  const std::size_t m = static_cast<std::size_t>(mesh.num_faces());
  for (int c = 0; c < 3; ++c) {
    std::vector<double> column(n);
    for (std::size_t i = 0; i < n; ++i) column[i] = mesh.V(static_cast<Eigen::Index>(i), c);
    size_t dims[2] = {n, 1};
    matvar_t* field = Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, column.data(), 0);
    Mat_VarSetStructFieldByName(surface, fields[c], 0, field);  // data copied (opt 0)
  }
  std::vector<double> triv(m * 3);  // column-major m×3
  for (std::size_t f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c)
      triv[static_cast<std::size_t>(c) * m + f] = mesh.F(static_cast<Eigen::Index>(f), c) + 1.0;
  size_t tri_dims[2] = {m, 3};
  Mat_VarSetStructFieldByName(
      surface, "TRIV", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, tri_dims, triv.data(), 0));
  REQUIRE(Mat_VarWrite(mat, surface, MAT_COMPRESSION_NONE) == 0);
  Mat_VarFree(surface);
  Mat_Close(mat);
}

// Deterministic non-uniform deformation so that every fixture shape has a distinct geometry.
TriMesh deformed_sphere(int levels, int variant) {
  TriMesh mesh = pr::test::icosphere(levels);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const double z = mesh.V(i, 2);
    mesh.V(i, 0) *= 1.0 + 0.05 * variant;
    mesh.V(i, 2) += 0.1 * std::sin(3.0 * z + variant);
  }
  mesh.V.col(1).array() += 2.0 * variant;  // off-centre, so centring is observable
  return mesh;
}

// Appends `extra` as a disjoint component (its vertices after or before `mesh`'s).
TriMesh with_component(const TriMesh& mesh, const TriMesh& extra, bool extra_first) {
  const TriMesh& first = extra_first ? extra : mesh;
  const TriMesh& second = extra_first ? mesh : extra;
  TriMesh out;
  out.V.resize(first.V.rows() + second.V.rows(), 3);
  out.V << first.V, second.V;
  out.F.resize(first.F.rows() + second.F.rows(), 3);
  out.F << first.F, (second.F.array() + first.num_vertices()).matrix();
  return out;
}

TriMesh tiny_tetrahedron() {
  TriMesh t;
  t.V.resize(4, 3);
  t.V << 10, 10, 10, 10.01, 10, 10, 10, 10.01, 10, 10, 10, 10.01;
  t.F.resize(4, 3);
  t.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return t;
}

template <typename Fn>
std::string error_message(Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

fs::path make_faust_tree(const fs::path& root, int count) {
  const fs::path registrations = root / "MPI-FAUST" / "training" / "registrations";
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "tr_reg_%03d.ply", i);
    write_ascii_ply(registrations / name, deformed_sphere(1, i));
  }
  return root / "MPI-FAUST";
}

}  // namespace

TEST_CASE("prepare_faust_reg: subject labels, checksums, centred unit-area meshes, identity ground truth") {
  ScratchDir scratch("faust");
  const fs::path raw = make_faust_tree(scratch.path / "raw", 20);
  const pr::PrepareOptions options{scratch.path / "data", false};
  const fs::path manifest_path = pr::prepare_faust_reg(raw, options);
  CHECK(manifest_path == options.data_root / "faust_reg" / "manifest.yaml");
  const Manifest manifest = pr::read_manifest(manifest_path);
  REQUIRE(manifest.shapes.size() == 20);
  CHECK(manifest.name == "faust_reg");
  CHECK(manifest.paper_dataset == "faust_reg");  // verify compares this column's cells with the paper's
  CHECK(manifest.label_kind == "subject");
  CHECK(manifest.reference_id == "tr_reg_000");
  CHECK(manifest.num_classes() == 2);
  const std::vector<int> labels = manifest.label_indices();
  for (std::size_t i = 0; i < manifest.shapes.size(); ++i) {
    const pr::ShapeEntry& shape = manifest.shapes[i];
    char id[32];
    std::snprintf(id, sizeof id, "tr_reg_%03zu", i);
    CHECK(shape.id == id);
    CHECK(shape.label == "subject_" + std::to_string(i / 10));
    CHECK(labels[i] == static_cast<int>(i / 10));
    CHECK(pr::sha256_file(manifest.mesh_path(shape)) == shape.sha256);
    const TriMesh mesh = pr::read_mesh(manifest.mesh_path(shape));
    CHECK(mesh.num_vertices() == shape.vertices);
    CHECK(mesh.num_faces() == shape.faces);
    CHECK(shape.vertices == 42);
    CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-9));
    CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-9);
    const std::vector<int> gt =
        pr::read_vertex_ints(manifest.folder / shape.correspondence_file, shape.vertices);
    for (int v = 0; v < shape.vertices; ++v) REQUIRE(gt[static_cast<std::size_t>(v)] == v);
  }
  // load_shape verifies the checksum and returns the validated mesh.
  CHECK(pr::load_shape(manifest, 3).num_vertices() == 42);
}

TEST_CASE("prepare_faust_reg: the registrations folder itself is accepted and the output is deterministic") {
  ScratchDir scratch("faust_det");
  const fs::path raw = make_faust_tree(scratch.path / "raw", 12);
  const pr::PrepareOptions first{scratch.path / "a", false};
  const pr::PrepareOptions second{scratch.path / "b", false};
  const int threads = pr::thread_count();
  pr::set_thread_count(1);
  const std::string manifest_a = pr::read_file(pr::prepare_faust_reg(raw, first));
  pr::set_thread_count(2);
  const std::string manifest_b =
      pr::read_file(pr::prepare_faust_reg(raw / "training" / "registrations", second));
  pr::set_thread_count(threads);
  // Only the informational source paths differ between the two raw_dir spellings.
  const Manifest a = pr::read_manifest(first.data_root / "faust_reg" / "manifest.yaml");
  const Manifest b = pr::read_manifest(second.data_root / "faust_reg" / "manifest.yaml");
  REQUIRE(a.shapes.size() == b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) CHECK(a.shapes[i].sha256 == b.shapes[i].sha256);
  CHECK(manifest_a.rfind("#", 0) == 0);  // the explanatory comment block comes first

  // Without overwrite an existing manifest is kept; with it the files are rebuilt identically.
  const fs::path mesh0 = a.mesh_path(a.shapes[0]);
  write_text(mesh0, "garbage");
  pr::prepare_faust_reg(raw, first);
  CHECK(pr::read_file(mesh0) == "garbage");
  pr::prepare_faust_reg(raw, pr::PrepareOptions{first.data_root, true});
  CHECK(pr::sha256_file(mesh0) == a.shapes[0].sha256);
  CHECK(pr::read_file(first.data_root / "faust_reg" / "manifest.yaml") == manifest_a);
}

TEST_CASE("prepare_faust_reg: missing or empty raw folders name what was expected") {
  ScratchDir scratch("faust_missing");
  const pr::PrepareOptions options{scratch.path / "data", false};
  const std::string missing =
      error_message([&] { pr::prepare_faust_reg(scratch.path / "nowhere", options); });
  CHECK_MESSAGE(contains(missing, (scratch.path / "nowhere").string()), missing);
  CHECK_MESSAGE(contains(missing, "MPI-FAUST"), missing);
  CHECK_THROWS_AS(pr::prepare_faust_reg(scratch.path / "nowhere", options), DatasetError);
  fs::create_directories(scratch.path / "empty");
  const std::string empty = error_message([&] { pr::prepare_faust_reg(scratch.path / "empty", options); });
  CHECK_MESSAGE(contains(empty, "no training/registrations/tr_reg_*.ply files found"), empty);
  CHECK_FALSE(fs::exists(options.data_root / "faust_reg" / "manifest.yaml"));
}

TEST_CASE("prepare_tosca: .vert/.tri and .mat releases, class labels, per-class ground truth") {
  ScratchDir scratch("tosca");
  const fs::path raw = scratch.path / "raw";
  // ASCII release, two classes; dog10 sorts after dog2 (numeric order within a class).
  write_tosca_ascii(raw / "ascii", "cat0", with_component(deformed_sphere(1, 0), tiny_tetrahedron(), false));
  write_tosca_ascii(raw / "ascii", "cat1", with_component(deformed_sphere(1, 1), tiny_tetrahedron(), true));
  for (const int k : {0, 2, 10}) {
    TriMesh dog = deformed_sphere(1, 2);
    dog.V = dog.V * (1.0 + 0.5 * k);  // similarity copies: identical after normalisation
    write_tosca_ascii(raw / "ascii", "dog" + std::to_string(k), dog);
  }
  // .mat release, a third class.
  const TriMesh horse0 = deformed_sphere(2, 3);
  const TriMesh horse1 = deformed_sphere(2, 4);
  write_tosca_mat(raw / "mat" / "horse0.mat", horse0);
  write_tosca_mat(raw / "mat" / "horse1.mat", horse1);

  const Manifest manifest =
      pr::read_manifest(pr::prepare_tosca(raw, pr::PrepareOptions{scratch.path / "data", false}));
  std::vector<std::string> ids, labels;
  for (const auto& shape : manifest.shapes) {
    ids.push_back(shape.id);
    labels.push_back(shape.label);
    CHECK(pr::sha256_file(manifest.mesh_path(shape)) == shape.sha256);
  }
  CHECK(ids == std::vector<std::string>{"cat0", "cat1", "dog0", "dog2", "dog10", "horse0", "horse1"});
  CHECK(labels == std::vector<std::string>{"cat", "cat", "dog", "dog", "dog", "horse", "horse"});
  CHECK(manifest.label_kind == "class");
  CHECK(manifest.num_classes() == 3);
  CHECK(manifest.label_indices() == std::vector<int>{0, 0, 1, 1, 1, 2, 2});

  // .mat reading: same faces in the same order (column-major TRIV, 1-based) and normalised positions.
  TriMesh expected = horse1;
  pr::center_and_normalize_area(expected);
  const TriMesh prepared_horse = pr::read_mesh(manifest.mesh_path(manifest.shapes[6]));
  REQUIRE(prepared_horse.num_faces() == horse1.num_faces());
  CHECK(prepared_horse.F == horse1.F);
  CHECK((prepared_horse.V - expected.V).cwiseAbs().maxCoeff() < 1e-12);

  // Within a class, gt indexes the null shape: identical geometry at corresponding vertices.
  const auto& dog10 = manifest.shapes[4];
  const std::vector<int> dog_gt =
      pr::read_vertex_ints(manifest.folder / dog10.correspondence_file, dog10.vertices);
  const TriMesh dog0_mesh = pr::read_mesh(manifest.mesh_path(manifest.shapes[2]));
  const TriMesh dog10_mesh = pr::read_mesh(manifest.mesh_path(dog10));
  for (int v = 0; v < dog10.vertices; ++v)
    REQUIRE((dog10_mesh.V.row(v) - dog0_mesh.V.row(dog_gt[static_cast<std::size_t>(v)])).norm() < 1e-9);

  // Validation dropped the stray component (end of cat0, start of cat1): gt follows the raw
  // numbering, so cat1's kept vertex j (raw j+4) maps to cat0's vertex j+4, or −1 past its end.
  const auto& cat0 = manifest.shapes[0];
  const auto& cat1 = manifest.shapes[1];
  CHECK(cat0.vertices == 42);
  CHECK(cat1.vertices == 42);
  const std::vector<int> cat_gt =
      pr::read_vertex_ints(manifest.folder / cat1.correspondence_file, cat1.vertices);
  for (int j = 0; j < 42; ++j) CHECK(cat_gt[static_cast<std::size_t>(j)] == (j + 4 < 42 ? j + 4 : -1));
}

TEST_CASE("prepare_tosca: malformed inputs are rejected with the file named") {
  ScratchDir scratch("tosca_bad");
  const pr::PrepareOptions options{scratch.path / "data", false};
  fs::create_directories(scratch.path / "empty");
  CHECK(contains(error_message([&] { pr::prepare_tosca(scratch.path / "empty", options); }),
                 "no TOSCA shapes found"));
  write_text(scratch.path / "lonely" / "wolf0.vert", "0 0 0\n");
  CHECK(contains(error_message([&] { pr::prepare_tosca(scratch.path / "lonely", options); }), "wolf0.tri"));
  write_text(scratch.path / "short" / "wolf0.vert", "0 0 0\n1 0\n");
  write_text(scratch.path / "short" / "wolf0.tri", "1 2 3\n");
  const std::string short_line = error_message([&] { pr::prepare_tosca(scratch.path / "short", options); });
  CHECK_MESSAGE(contains(short_line, "wolf0.vert: line 2: expected 3 numbers"), short_line);
}

TEST_CASE("import_dataset: recursive, sorted, labels from the regex's first group") {
  ScratchDir scratch("import");
  const fs::path raw = scratch.path / "meshes";
  write_obj(raw / "b" / "chair_02.obj", deformed_sphere(1, 1));
  write_ascii_ply(raw / "a" / "chair_01.ply", deformed_sphere(1, 2));
  pr::write_off(raw / "table_1.off", deformed_sphere(1, 3));
  write_text(raw / "notes.txt", "not a mesh");
  const pr::PrepareOptions options{scratch.path / "data", false};
  const Manifest manifest =
      pr::read_manifest(pr::import_dataset("furniture", raw, "^([a-z]+)_[0-9]+$", options));
  REQUIRE(manifest.shapes.size() == 3);
  CHECK(manifest.paper_dataset.empty());  // imported meshes are never the paper's dataset
  CHECK(pr::read_file(options.data_root / "furniture" / "manifest.yaml").find("\npaper_dataset:") ==
        std::string::npos);
  CHECK(manifest.shapes[0].id == "a_chair_01");
  CHECK(manifest.shapes[1].id == "b_chair_02");
  CHECK(manifest.shapes[2].id == "table_1");
  CHECK(manifest.shapes[0].label == "chair");
  CHECK(manifest.shapes[1].label == "chair");
  CHECK(manifest.shapes[2].label == "table");
  CHECK(manifest.shapes[2].correspondence_file.empty());
  for (const auto& shape : manifest.shapes)
    CHECK(pr::surface_area(pr::read_mesh(manifest.mesh_path(shape))) == doctest::Approx(1.0).epsilon(1e-9));

  // No capture group: the whole match is the label.
  const Manifest whole = pr::read_manifest(pr::import_dataset("letters", raw, "^[a-z]", options));
  CHECK(whole.shapes[0].label == "c");
  CHECK(whole.shapes[2].label == "t");

  // A data root inside the input folder: a second import must not re-import the first one's output.
  const pr::PrepareOptions inside{raw / "data", true};
  REQUIRE(pr::read_manifest(pr::import_dataset("nested", raw, "^([a-z]+)_[0-9]+$", inside)).shapes.size() ==
          3);
  CHECK(pr::read_manifest(pr::import_dataset("nested", raw, "^([a-z]+)_[0-9]+$", inside)).shapes.size() == 3);
  fs::remove_all(raw / "data");

  write_text(raw / "zzz.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string message =
      error_message([&] { pr::import_dataset("other", raw, "^([a-z]+)_[0-9]+$", options); });
  CHECK_MESSAGE(contains(message, "zzz.off"), message);
  CHECK_MESSAGE(contains(message, "^([a-z]+)_[0-9]+$"), message);
  CHECK_THROWS_AS(pr::import_dataset("other", raw, "^([a-z]+)_[0-9]+$", options), DatasetError);
  CHECK_FALSE(fs::exists(options.data_root / "other" / "manifest.yaml"));
  CHECK_THROWS_AS(pr::import_dataset("bad", raw, "([a-z", options), pr::InvalidInputError);
}

TEST_CASE("manifest: write/read round trip keeps every field") {
  ScratchDir scratch("roundtrip");
  Manifest manifest;
  manifest.name = "demo";
  manifest.description = "quotes ' \" and colons: # not a comment";
  manifest.label_kind = "class";
  manifest.synthetic = true;
  manifest.reference_id = "b";
  manifest.reference_file = "ref/template.off";
  manifest.generator = "paper_repro test --flag=1";
  manifest.paper_dataset = "tosca";
  pr::ShapeEntry b{"b", "meshes/b.off", "zebra",      "fit",       std::string(64, 'a'), 10,
                   16,  "gt/b.txt",     "side/b.txt", "/raw/b.ply"};
  pr::ShapeEntry a{"a", "meshes/a.off", "ant", "eval", std::string(64, 'b'), 7, 10, "", "", ""};
  pr::ShapeEntry c{"c", "meshes/c.off", "yes", "all", std::string(64, 'c'), 1, 2, "", "",
                   ""};  // YAML-special word
  manifest.shapes = {b, a, c};
  const fs::path path = scratch.path / "demo" / "manifest.yaml";
  pr::write_manifest(path, manifest);
  const Manifest back = pr::read_manifest(path);
  // Words that YAML 1.1 readers would turn into booleans stay strings for every reader.
  CHECK(contains(pr::read_file(path), "label: \"yes\""));
  CHECK(back.name == manifest.name);
  CHECK(back.description == manifest.description);
  CHECK(back.label_kind == manifest.label_kind);
  CHECK(back.paper_dataset == "tosca");
  CHECK(back.synthetic);
  CHECK(back.reference_id == manifest.reference_id);
  CHECK(back.reference_file == manifest.reference_file);
  CHECK(back.generator == manifest.generator);
  CHECK(back.folder == path.parent_path());
  REQUIRE(back.shapes.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& x = manifest.shapes[i];
    const auto& y = back.shapes[i];
    CHECK(x.id == y.id);
    CHECK(x.file == y.file);
    CHECK(x.label == y.label);
    CHECK(x.split == y.split);
    CHECK(x.sha256 == y.sha256);
    CHECK(x.vertices == y.vertices);
    CHECK(x.faces == y.faces);
    CHECK(x.correspondence_file == y.correspondence_file);
    CHECK(x.side_file == y.side_file);
    CHECK(x.source == y.source);
  }
  CHECK(back.mesh_path(back.shapes[0]) == path.parent_path() / "meshes/b.off");
  // Labels numbered by sorted label string: ant=0, yes=1, zebra=2.
  CHECK(back.label_indices() == std::vector<int>{2, 0, 1});
  CHECK(back.num_classes() == 3);
}

TEST_CASE("manifest: malformed files name the file, the entry and the key") {
  ScratchDir scratch("malformed");
  const std::string good =
      "  - {id: a, file: meshes/a.off, label: x, sha256: " + std::string(64, '0') + "}\n";
  const fs::path missing_key = scratch.path / "missing.yaml";
  write_text(missing_key, "name: t\nshapes:\n" + good + "  - {id: b, file: meshes/b.off, label: x}\n");
  const std::string message = error_message([&] { pr::read_manifest(missing_key); });
  CHECK(message == missing_key.string() + ": shapes[1]: missing key 'sha256'");
  CHECK_THROWS_AS(pr::read_manifest(missing_key), DatasetError);

  const fs::path bad_int = scratch.path / "bad_int.yaml";
  write_text(bad_int, "name: t\nshapes:\n  - {id: a, file: f, label: x, sha256: s, vertices: many}\n");
  CHECK(contains(error_message([&] { pr::read_manifest(bad_int); }), "shapes[0]: key 'vertices'"));
  const fs::path duplicate = scratch.path / "dup.yaml";
  write_text(duplicate, "name: t\nshapes:\n" + good + good);
  CHECK(contains(error_message([&] { pr::read_manifest(duplicate); }), "shapes[1]: duplicate id 'a'"));
  const fs::path no_name = scratch.path / "no_name.yaml";
  write_text(no_name, "shapes: []\n");
  CHECK(error_message([&] { pr::read_manifest(no_name); }) == no_name.string() + ": missing key 'name'");
  CHECK(contains(error_message([&] { pr::read_manifest(scratch.path / "absent.yaml"); }), "absent.yaml"));
  const fs::path broken = scratch.path / "broken.yaml";
  write_text(broken, "name: [unclosed\n");
  CHECK_THROWS_AS(pr::read_manifest(broken), DatasetError);
}

TEST_CASE("load_shape: a modified file fails the checksum") {
  ScratchDir scratch("checksum");
  const Manifest manifest = pr::read_manifest(pr::prepare_faust_reg(
      make_faust_tree(scratch.path / "raw", 2), pr::PrepareOptions{scratch.path / "data", false}));
  const fs::path mesh_path = manifest.mesh_path(manifest.shapes[1]);
  std::ofstream(mesh_path, std::ios::app) << "\n";
  const std::string message = error_message([&] { pr::load_shape(manifest, 1); });
  CHECK_MESSAGE(contains(message, "checksum"), message);
  CHECK_MESSAGE(contains(message, mesh_path.string()), message);
  CHECK_THROWS_AS(pr::load_shape(manifest, 1), DatasetError);
  CHECK_NOTHROW(pr::load_shape(manifest, 0));
  CHECK_THROWS_AS(pr::load_shape(manifest, 2), DatasetError);
  fs::remove(manifest.mesh_path(manifest.shapes[0]));
  CHECK_THROWS_AS(pr::load_shape(manifest, 0), DatasetError);
}

TEST_CASE("read_vertex_ints: round trip, length and format checks") {
  ScratchDir scratch("ints");
  const fs::path path = scratch.path / "gt" / "x.txt";
  pr::write_vertex_ints(path, {3, -1, 0, 7});
  CHECK(pr::read_vertex_ints(path, 4) == std::vector<int>{3, -1, 0, 7});
  const std::string mismatch = error_message([&] { pr::read_vertex_ints(path, 5); });
  CHECK_MESSAGE(contains(mismatch, path.string()), mismatch);
  CHECK_MESSAGE(contains(mismatch, "expected 5 values"), mismatch);
  CHECK_MESSAGE(contains(mismatch, "found 4"), mismatch);
  CHECK_THROWS_AS(pr::read_vertex_ints(path, 3), DatasetError);
  write_text(path, "1\n2.5\n");
  CHECK(contains(error_message([&] { pr::read_vertex_ints(path, 2); }),
                 "line 2: expected one integer, got '2.5'"));
  CHECK_THROWS_AS(pr::read_vertex_ints(scratch.path / "none.txt", 1), DatasetError);
}

TEST_CASE("dataset_status: missing, raw_present and prepared") {
  ScratchDir scratch("status");
  const fs::path root = scratch.path / "data";
  fs::create_directories(root / "raw" / "tosca");
  pr::prepare_faust_reg(make_faust_tree(scratch.path / "raw", 3), pr::PrepareOptions{root, false});
  const auto status = pr::dataset_status(root);
  REQUIRE(status.size() == 8);  // the paper's five, then faust_r, scape_r, tosca_r
  CHECK(status[0].name == "faust_reg");
  CHECK(status[0].state == pr::DatasetState::prepared);
  CHECK(status[0].shapes == 3);
  CHECK(status[0].where == root / "faust_reg" / "manifest.yaml");
  CHECK(status[1].name == "tosca");
  CHECK(status[1].state == pr::DatasetState::raw_present);
  CHECK(status[2].name == "kids");
  CHECK(status[2].state == pr::DatasetState::missing);
  CHECK(status[3].name == "shrec20b");
  CHECK(status[4].name == "scape");
  CHECK(contains(status[0].download_hint, "faust.is.tue.mpg.de"));
  CHECK(contains(status[4].download_hint, "not used for class retrieval"));
  CHECK(std::string(pr::to_string(pr::DatasetState::raw_present)) == "raw_present");
}

TEST_CASE("default_data_root: PAPER_REPRO_DATA overrides ./data") {
  const char* previous = std::getenv("PAPER_REPRO_DATA");
  const std::string saved = previous ? previous : "";
  ::setenv("PAPER_REPRO_DATA", "/some/where", 1);
  CHECK(pr::default_data_root() == fs::path("/some/where"));
  ::unsetenv("PAPER_REPRO_DATA");
  CHECK(pr::default_data_root() == fs::path("data"));
  if (previous) ::setenv("PAPER_REPRO_DATA", saved.c_str(), 1);
}

TEST_CASE("import_dataset: real scanned meshes (libcgal-demo) are cleaned, centred and area-normalised") {
  const fs::path blobby = pr::test::cgal_mesh("blobby_3cc.off");  // three connected components
  const fs::path cow = pr::test::cgal_mesh("cow.off");
  ScratchDir scratch("real");
  fs::create_directories(scratch.path / "raw");
  fs::copy_file(blobby, scratch.path / "raw" / "blobby_3cc.off");
  fs::copy_file(cow, scratch.path / "raw" / "cow.off");
  const Manifest manifest = pr::read_manifest(pr::import_dataset(
      "real", scratch.path / "raw", "^[a-z]+", pr::PrepareOptions{scratch.path / "data", false}));
  REQUIRE(manifest.shapes.size() == 2);
  const TriMesh raw_blobby = pr::read_mesh(blobby);
  const TriMesh prepared_blobby = pr::load_shape(manifest, 0);
  int components = 0;
  pr::connected_components(prepared_blobby, &components);
  CHECK(components == 1);
  CHECK(prepared_blobby.num_vertices() < raw_blobby.num_vertices());
  for (std::size_t i = 0; i < 2; ++i) {
    const TriMesh mesh = pr::load_shape(manifest, i);
    CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-9));
    CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-9);
  }
}

// ---- Kids, SHREC'20 B, SCAPE, remeshed variants -------------------------------------------------

namespace {

void write_off_file(const fs::path& path, const TriMesh& mesh) {
  fs::create_directories(path.parent_path());
  pr::write_off(path, mesh);
}

std::vector<std::string> ids_of(const Manifest& manifest) {
  std::vector<std::string> ids;
  for (const auto& shape : manifest.shapes) ids.push_back(shape.id);
  return ids;
}

std::vector<std::string> labels_of(const Manifest& manifest) {
  std::vector<std::string> labels;
  for (const auto& shape : manifest.shapes) labels.push_back(shape.label);
  return labels;
}

// Every processed mesh: checksum matches, counts match, centred, area 1.
void check_processed(const Manifest& manifest) {
  for (const auto& shape : manifest.shapes) {
    CHECK(pr::sha256_file(manifest.mesh_path(shape)) == shape.sha256);
    const TriMesh mesh = pr::read_mesh(manifest.mesh_path(shape));
    CHECK(mesh.num_vertices() == shape.vertices);
    CHECK(mesh.num_faces() == shape.faces);
    CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-9));
    CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-9);
  }
}

// `mesh` with an unreferenced vertex inserted at raw index `at` (later vertices shift by one).
TriMesh with_isolated_vertex(const TriMesh& mesh, int at, const Eigen::RowVector3d& position) {
  TriMesh out;
  out.V.resize(mesh.V.rows() + 1, 3);
  out.V.topRows(at) = mesh.V.topRows(at);
  out.V.row(at) = position;
  out.V.bottomRows(mesh.V.rows() - at) = mesh.V.bottomRows(mesh.V.rows() - at);
  out.F = mesh.F;
  for (Eigen::Index f = 0; f < out.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (out.F(f, c) >= at) ++out.F(f, c);
  return out;
}

// Shape vertex shape_of_template[t] is template vertex t (a renumbered copy of `base`).
TriMesh renumbered_copy(const TriMesh& base, const std::vector<int>& shape_of_template) {
  TriMesh out;
  out.V.resize(base.V.rows(), 3);
  for (Eigen::Index t = 0; t < base.V.rows(); ++t)
    out.V.row(shape_of_template[static_cast<std::size_t>(t)]) = base.V.row(t);
  out.F.resize(base.F.rows(), 3);
  for (Eigen::Index f = 0; f < base.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = shape_of_template[static_cast<std::size_t>(base.F(f, c))];
  return out;
}

std::vector<int> affine_permutation(int n, int multiplier, int offset) {  // multiplier coprime to n
  std::vector<int> permutation(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) permutation[static_cast<std::size_t>(t)] = (t * multiplier + offset) % n;
  return permutation;
}

void write_vts(const fs::path& path, const std::vector<int>& one_based, bool matlab_ascii = false) {
  std::string text;
  for (const int value : one_based) {
    char buffer[32];
    if (matlab_ascii)
      std::snprintf(buffer, sizeof buffer, "   %.7e\n", static_cast<double>(value));  // save -ascii
    else
      std::snprintf(buffer, sizeof buffer, "%d\n", value);
    text += buffer;
  }
  write_text(path, text);
}

// A small remeshed dataset: each shape a renumbered copy of `base`, .vts = 1-based shape vertex of
// every template vertex.
void write_remeshed_shape(const fs::path& raw, const std::string& stem, const TriMesh& base, int multiplier) {
  const std::vector<int> shape_of_template = affine_permutation(base.num_vertices(), multiplier, 3);
  write_off_file(raw / "off" / (stem + ".off"), renumbered_copy(base, shape_of_template));
  std::vector<int> vts;
  for (const int v : shape_of_template) vts.push_back(v + 1);
  write_vts(raw / "corres" / (stem + ".vts"), vts);
}

}  // namespace

TEST_CASE(
    "prepare_kids: subject from the trailing pose number (0- or 1-based), OFF and PLY, no ground truth") {
  ScratchDir scratch("kids");
  const fs::path raw = scratch.path / "raw";
  int variant = 0;
  for (const char* stem : {"kid00", "kid15", "kid16", "kid31"})
    write_off_file(raw / (std::string(stem) + ".off"), deformed_sphere(1, variant++));
  for (const char* stem : {"kid01", "kid17"})
    write_ascii_ply(raw / (std::string(stem) + ".ply"), deformed_sphere(1, variant++));
  const Manifest manifest =
      pr::read_manifest(pr::prepare_kids(raw, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(manifest.name == "kids");
  CHECK(manifest.label_kind == "subject");
  CHECK(ids_of(manifest) == std::vector<std::string>{"kid00", "kid01", "kid15", "kid16", "kid17", "kid31"});
  CHECK(labels_of(manifest) == std::vector<std::string>{"subject_0", "subject_0", "subject_0", "subject_1",
                                                        "subject_1", "subject_1"});
  CHECK(manifest.num_classes() == 2);
  for (const auto& shape : manifest.shapes) CHECK(shape.correspondence_file.empty());
  check_processed(manifest);

  // 1-based numbering (smallest number 1): kid16 is still the first child, kid17 the second.
  const fs::path one_based = scratch.path / "one_based";
  for (const char* stem : {"kid01", "kid16", "kid17", "kid32"})
    write_off_file(one_based / (std::string(stem) + ".off"), deformed_sphere(1, 1));
  CHECK(labels_of(pr::read_manifest(
            pr::prepare_kids(one_based, pr::PrepareOptions{scratch.path / "data1", false}))) ==
        std::vector<std::string>{"subject_0", "subject_0", "subject_1", "subject_1"});

  // One folder per child: the folder names the subject and the id keeps it (no collision).
  const fs::path folders = scratch.path / "folders";
  write_off_file(folders / "kid_a" / "pose00.off", deformed_sphere(1, 0));
  write_off_file(folders / "kid_a" / "pose01.off", deformed_sphere(1, 1));
  write_off_file(folders / "kid_b" / "pose00.off", deformed_sphere(1, 2));
  const Manifest by_folder =
      pr::read_manifest(pr::prepare_kids(folders, pr::PrepareOptions{scratch.path / "data2", false}));
  CHECK(ids_of(by_folder) == std::vector<std::string>{"kid_a_pose00", "kid_a_pose01", "kid_b_pose00"});
  CHECK(labels_of(by_folder) == std::vector<std::string>{"kid_a", "kid_a", "kid_b"});

  // Missing folder, or a name without a pose number, is named in the error.
  const std::string missing = error_message([&] {
    pr::prepare_kids(scratch.path / "nowhere", pr::PrepareOptions{scratch.path / "data3", false});
  });
  CHECK_MESSAGE(contains(missing, (scratch.path / "nowhere").string()), missing);
  CHECK_MESSAGE(contains(missing, "cvg.cit.tum.de/data/datasets/kids"), missing);
  write_off_file(scratch.path / "nonumber" / "kid.off", deformed_sphere(1, 0));
  const std::string no_number = error_message([&] {
    pr::prepare_kids(scratch.path / "nonumber", pr::PrepareOptions{scratch.path / "data3", false});
  });
  CHECK_MESSAGE(contains(no_number, "kid.off: file stem has no trailing pose number"), no_number);
  CHECK_THROWS_AS(
      pr::prepare_kids(scratch.path / "nonumber", pr::PrepareOptions{scratch.path / "data3", false}),
      DatasetError);
  CHECK_FALSE(fs::exists(scratch.path / "data3" / "kids" / "manifest.yaml"));
}

TEST_CASE(
    "prepare_shrec20b: class from the stem without the _<letter> suffix, OBJ/PLY/OFF, low resolution "
    "skipped") {
  ScratchDir scratch("shrec20b");
  const fs::path raw = scratch.path / "raw";
  const fs::path models = raw / "SHREC20b_hires" / "models";
  const TriMesh camel_a = deformed_sphere(2, 1);
  write_obj(models / "camel_a.obj", camel_a);
  write_ascii_ply(models / "camel_b.ply", deformed_sphere(1, 2));
  write_obj(models / "bison.obj", deformed_sphere(1, 3));
  write_off_file(models / "cow.off", deformed_sphere(1, 4));
  write_obj(models / "elephant_a.obj", deformed_sphere(1, 5));
  write_obj(models / "Elephant_B.obj", deformed_sphere(1, 6));
  write_obj(raw / "SHREC20b_lores" / "models" / "bison.obj",
            deformed_sphere(1, 7));  // would duplicate 'bison'
  write_text(raw / "SHREC20b_hires_gts" / "bison.mat", "not read");
  const Manifest manifest =
      pr::read_manifest(pr::prepare_shrec20b(raw, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(manifest.name == "shrec20b");
  CHECK(manifest.label_kind == "class");
  CHECK(ids_of(manifest) ==
        std::vector<std::string>{"Elephant_B", "bison", "camel_a", "camel_b", "cow", "elephant_a"});
  CHECK(labels_of(manifest) ==
        std::vector<std::string>{"elephant", "bison", "camel", "camel", "cow", "elephant"});
  CHECK(manifest.num_classes() == 4);
  CHECK(contains(manifest.shapes[1].source, "SHREC20b_hires"));
  check_processed(manifest);
  // The OBJ's faces and (normalised) positions are kept as read.
  TriMesh expected = camel_a;
  pr::center_and_normalize_area(expected);
  const TriMesh prepared = pr::read_mesh(manifest.mesh_path(manifest.shapes[2]));
  CHECK(prepared.F == camel_a.F);
  CHECK((prepared.V - expected.V).cwiseAbs().maxCoeff() < 1e-12);

  // The same stem twice (outside any 'lores' folder) is ambiguous: both files are named.
  write_obj(scratch.path / "dup" / "x" / "dog.obj", deformed_sphere(1, 0));
  write_off_file(scratch.path / "dup" / "y" / "dog.off", deformed_sphere(1, 1));
  const std::string duplicate = error_message([&] {
    pr::prepare_shrec20b(scratch.path / "dup", pr::PrepareOptions{scratch.path / "data2", false});
  });
  CHECK_MESSAGE(contains(duplicate, "dog.obj"), duplicate);
  CHECK_MESSAGE(contains(duplicate, "dog.off"), duplicate);
  const std::string missing = error_message([&] {
    pr::prepare_shrec20b(scratch.path / "nowhere", pr::PrepareOptions{scratch.path / "data2", false});
  });
  CHECK_MESSAGE(contains(missing, (scratch.path / "nowhere").string() + ": does not exist"), missing);
  CHECK_MESSAGE(contains(missing, "robertodyke.com/shrec2020"), missing);
}

TEST_CASE("prepare_scape: one label, identity ground truth that follows vertices dropped by validation") {
  ScratchDir scratch("scape");
  const fs::path raw = scratch.path / "raw";
  // A 43-vertex template whose vertex 7 is the centroid of face 0: unreferenced (dropped by
  // validation) in the "isolated" meshes, used by three faces that split face 0 in the "split" mesh.
  // Splitting a face at its centroid keeps the area and the area-weighted centroid, so all meshes
  // normalise to the same positions.
  const TriMesh sphere = deformed_sphere(1, 1);
  const Eigen::RowVector3d centroid =
      (sphere.V.row(sphere.F(0, 0)) + sphere.V.row(sphere.F(0, 1)) + sphere.V.row(sphere.F(0, 2))) / 3.0;
  const TriMesh isolated = with_isolated_vertex(sphere, 7, centroid);
  TriMesh split = isolated;
  const Eigen::RowVector3i corners = isolated.F.row(0);
  split.F.resize(isolated.F.rows() + 2, 3);
  split.F.topRows(isolated.F.rows() - 1) = isolated.F.bottomRows(isolated.F.rows() - 1);
  split.F.bottomRows(3) << corners(0), corners(1), 7, corners(1), corners(2), 7, corners(2), corners(0), 7;
  TriMesh scaled = isolated;
  scaled.V *= 3.0;
  write_ascii_ply(raw / "meshes" / "mesh000.ply", isolated);
  write_off_file(raw / "meshes" / "mesh001.off", split);
  write_ascii_ply(raw / "meshes" / "mesh002.ply", scaled);
  write_off_file(raw / "template.off", sphere);  // not a mesh### file: ignored

  const Manifest manifest =
      pr::read_manifest(pr::prepare_scape(raw, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(manifest.name == "scape");
  CHECK(ids_of(manifest) == std::vector<std::string>{"mesh000", "mesh001", "mesh002"});
  CHECK(labels_of(manifest) == std::vector<std::string>{"scape", "scape", "scape"});
  CHECK(manifest.num_classes() == 1);
  CHECK(manifest.reference_id == "mesh000");
  check_processed(manifest);
  REQUIRE(manifest.shapes[0].vertices == 42);
  REQUIRE(manifest.shapes[1].vertices == 43);
  REQUIRE(manifest.shapes[2].vertices == 42);
  const TriMesh reference = pr::read_mesh(manifest.mesh_path(manifest.shapes[0]));
  // mesh001 keeps raw vertex 7, which the reference lost: −1 there, and raw v > 7 is reference v − 1.
  const std::vector<int> gt_split =
      pr::read_vertex_ints(manifest.folder / manifest.shapes[1].correspondence_file, 43);
  const TriMesh split_prepared = pr::read_mesh(manifest.mesh_path(manifest.shapes[1]));
  for (int v = 0; v < 43; ++v) {
    REQUIRE(gt_split[static_cast<std::size_t>(v)] == (v < 7 ? v : v == 7 ? -1 : v - 1));
    if (v != 7)
      REQUIRE((split_prepared.V.row(v) - reference.V.row(gt_split[static_cast<std::size_t>(v)])).norm() <
              1e-9);
  }
  const std::vector<int> gt_scaled =
      pr::read_vertex_ints(manifest.folder / manifest.shapes[2].correspondence_file, 42);
  const TriMesh scaled_prepared = pr::read_mesh(manifest.mesh_path(manifest.shapes[2]));
  for (int v = 0; v < 42; ++v) {
    REQUIRE(gt_scaled[static_cast<std::size_t>(v)] == v);
    REQUIRE((scaled_prepared.V.row(v) - reference.V.row(v)).norm() < 1e-9);
  }

  const std::string missing = error_message([&] {
    pr::prepare_scape(scratch.path / "nowhere", pr::PrepareOptions{scratch.path / "data2", false});
  });
  CHECK_MESSAGE(contains(missing, (scratch.path / "nowhere").string()), missing);
  CHECK_MESSAGE(contains(missing, "mesh000"), missing);
  fs::create_directories(scratch.path / "empty");
  CHECK(
      contains(error_message([&] {
                 pr::prepare_scape(scratch.path / "empty", pr::PrepareOptions{scratch.path / "data2", false});
               }),
               "no mesh###.ply / mesh###.off files found"));
}

TEST_CASE("prepare_remeshed: .vts template correspondences in both directions, across validation") {
  ScratchDir scratch("remeshed");
  const fs::path raw = scratch.path / "raw";
  const TriMesh base = deformed_sphere(1, 2);  // the common template, 42 vertices
  const int n = base.num_vertices();
  TriMesh normalised_template = base;
  pr::center_and_normalize_area(normalised_template);

  // tr_reg_000: a renumbered copy; its .vts in MATLAB's `save -ascii` float notation.
  const std::vector<int> perm0 = affine_permutation(n, 5, 3);
  write_off_file(raw / "off" / "tr_reg_000.off", renumbered_copy(base, perm0));
  std::vector<int> vts0;
  for (const int v : perm0) vts0.push_back(v + 1);
  write_vts(raw / "corres" / "tr_reg_000.vts", vts0, true);
  // tr_reg_001: isolated vertex at raw index 5 (dropped by validation); template vertex 0 points at it.
  const std::vector<int> perm1 = affine_permutation(n, 11, 1);
  write_off_file(raw / "off" / "tr_reg_001.off",
                 with_isolated_vertex(renumbered_copy(base, perm1), 5, Eigen::RowVector3d(9, 9, 9)));
  std::vector<int> vts1;
  for (const int v : perm1) vts1.push_back((v < 5 ? v : v + 1) + 1);
  vts1[0] = 6;
  write_vts(raw / "corres" / "tr_reg_001.vts", vts1);
  // tr_reg_010 (PLY): template vertices 1 and 2 both land on perm2[2] (many-to-one, as after remeshing).
  const std::vector<int> perm2 = affine_permutation(n, 13, 0);
  write_ascii_ply(raw / "off" / "tr_reg_010.ply", renumbered_copy(base, perm2));
  std::vector<int> vts2;
  for (const int v : perm2) vts2.push_back(v + 1);
  vts2[1] = vts2[2];
  write_vts(raw / "corres" / "tr_reg_010.vts", vts2);
  write_vts(raw / "corres" / "tr_reg_099.vts", vts2);  // no mesh: ignored with a warning

  const Manifest manifest = pr::read_manifest(
      pr::prepare_remeshed("faust-r", raw, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(manifest.name == "faust_r");
  CHECK(manifest.reference_id.empty());  // gt indexes the template, which is not a shape
  CHECK(ids_of(manifest) == std::vector<std::string>{"tr_reg_000", "tr_reg_001", "tr_reg_010"});
  CHECK(labels_of(manifest) == std::vector<std::string>{"subject_0", "subject_0", "subject_1"});
  check_processed(manifest);
  const std::vector<const std::vector<int>*> perms = {&perm0, &perm1, &perm2};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& shape = manifest.shapes[i];
    REQUIRE(shape.vertices == n);
    const TriMesh mesh = pr::read_mesh(manifest.mesh_path(shape));
    const std::vector<int> to_shape = pr::read_template_correspondence(manifest, shape);
    const std::vector<int> to_template = pr::read_vertex_ints(manifest.folder / shape.correspondence_file, n);
    REQUIRE(to_shape.size() == static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) {
      const int expected = i == 1 && t == 0   ? -1
                           : i == 2 && t == 1 ? (*perms[i])[2]
                                              : (*perms[i])[static_cast<std::size_t>(t)];
      REQUIRE(to_shape[static_cast<std::size_t>(t)] == expected);
      if (expected >= 0 && !(i == 2 && t == 1))  // same normalised position as the template vertex
        REQUIRE((mesh.V.row(expected) - normalised_template.V.row(t)).norm() < 1e-9);
    }
    for (int t = 0; t < n; ++t) {
      const int v = (*perms[i])[static_cast<std::size_t>(t)];
      // Shape → template: the smallest template vertex landing on v; −1 when none does.
      const int expected = (i == 1 && t == 0) || (i == 2 && t == 1) ? -1 : i == 2 && t == 2 ? 1 : t;
      REQUIRE(to_template[static_cast<std::size_t>(v)] == expected);
    }
  }
  CHECK_THROWS_AS(pr::read_template_correspondence(manifest, pr::ShapeEntry{}), DatasetError);

  // tosca_r: class = stem without digits, natural order; scape_r: one label.
  const fs::path tosca = scratch.path / "tosca_r";
  for (const auto& [stem, multiplier] :
       std::vector<std::pair<std::string, int>>{{"cat10", 5}, {"cat2", 11}, {"dog0", 13}, {"cat0", 17}})
    write_remeshed_shape(tosca, stem, base, multiplier);
  const Manifest tosca_r = pr::read_manifest(
      pr::prepare_remeshed("tosca_r", tosca, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(ids_of(tosca_r) == std::vector<std::string>{"cat0", "cat2", "cat10", "dog0"});
  CHECK(labels_of(tosca_r) == std::vector<std::string>{"cat", "cat", "cat", "dog"});
  CHECK(tosca_r.label_kind == "class");
  CHECK(
      tosca_r.paper_dataset.empty());  // a remeshed variant stands in for tosca, it is not the paper's tosca
  const fs::path scape = scratch.path / "scape_r";
  write_remeshed_shape(scape, "mesh000", base, 5);
  write_remeshed_shape(scape, "mesh001", base, 11);
  const Manifest scape_r = pr::read_manifest(
      pr::prepare_remeshed("scape_r", scape, pr::PrepareOptions{scratch.path / "data", false}));
  CHECK(labels_of(scape_r) == std::vector<std::string>{"scape", "scape"});
  CHECK(scape_r.num_classes() == 1);
}

TEST_CASE("prepare_remeshed: malformed .vts files, missing files and folders are named") {
  ScratchDir scratch("remeshed_bad");
  const TriMesh base = deformed_sphere(1, 0);  // 42 vertices
  const pr::PrepareOptions options{scratch.path / "data", false};
  auto prepare = [&](const fs::path& raw) {
    return error_message([&] { pr::prepare_remeshed("tosca_r", raw, options); });
  };

  const fs::path range = scratch.path / "range";
  write_remeshed_shape(range, "cat0", base, 5);
  write_remeshed_shape(range, "cat1", base, 11);
  std::vector<int> too_big(42, 1);
  too_big[17] = 43;
  write_vts(range / "corres" / "cat1.vts", too_big);
  const std::string out_of_range = prepare(range);
  CHECK_MESSAGE(contains(out_of_range, (range / "corres" / "cat1.vts").string() +
                                           ": line 18: vertex index 43 out of range 1..42"),
                out_of_range);
  CHECK_THROWS_AS(pr::prepare_remeshed("tosca_r", range, options), DatasetError);
  write_vts(range / "corres" / "cat1.vts", std::vector<int>(42, 0));  // 0-based file: 0 is out of range
  CHECK(contains(prepare(range), "cat1.vts: line 1: vertex index 0 out of range"));
  write_text(range / "corres" / "cat1.vts", "1\n2.5\n");
  CHECK(contains(prepare(range), "cat1.vts: line 2: expected one integer vertex index, got '2.5'"));

  const fs::path count = scratch.path / "count";
  write_remeshed_shape(count, "cat0", base, 5);
  write_remeshed_shape(count, "cat1", base, 11);
  write_remeshed_shape(count, "cat2", base, 13);
  write_vts(count / "corres" / "cat2.vts", std::vector<int>(41, 1));
  const std::string wrong_count = prepare(count);
  CHECK_MESSAGE(contains(wrong_count, (count / "corres" / "cat2.vts").string() + ": 41 vertex indices"),
                wrong_count);
  CHECK_MESSAGE(contains(wrong_count, "have 42 (one line per template vertex)"), wrong_count);
  CHECK_FALSE(fs::exists(options.data_root / "tosca_r" / "manifest.yaml"));

  const fs::path unmatched = scratch.path / "unmatched";
  write_remeshed_shape(unmatched, "cat0", base, 5);
  write_off_file(unmatched / "off" / "cat1.off", base);
  const std::string no_vts = prepare(unmatched);
  CHECK_MESSAGE(contains(no_vts, (unmatched / "off" / "cat1.off").string() + ": no matching cat1.vts"),
                no_vts);

  const std::string missing = prepare(scratch.path / "nowhere");
  CHECK_MESSAGE(contains(missing, (scratch.path / "nowhere").string() + ": does not exist"), missing);
  CHECK_MESSAGE(contains(missing, ".vts"), missing);
  CHECK_THROWS_AS(pr::prepare_remeshed("shrec_r", range, options), pr::UnknownNameError);
}

TEST_CASE("dataset_status: the new datasets name their providers") {
  ScratchDir scratch("status_new");
  const fs::path root = scratch.path / "data";
  fs::create_directories(root / "raw" / "kids");
  const auto status = pr::dataset_status(root);
  REQUIRE(status.size() == 8);
  const std::vector<std::string> names = {"faust_reg", "tosca",   "kids",    "shrec20b",
                                          "scape",     "faust_r", "scape_r", "tosca_r"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    CHECK(status[i].name == names[i]);
    const std::string command =
        "data prepare " + (names[i] == "faust_reg" ? std::string("faust-reg") : names[i]);
    CHECK_MESSAGE(contains(status[i].download_hint, command), status[i].download_hint);
  }
  CHECK(status[2].state == pr::DatasetState::raw_present);
  CHECK(status[2].where == root / "raw" / "kids");
  CHECK(status[3].state == pr::DatasetState::missing);
  CHECK(contains(status[2].download_hint, "cvg.cit.tum.de/data/datasets/kids"));
  CHECK(contains(status[3].download_hint, "robertodyke.com/shrec2020"));
  CHECK(contains(status[4].download_hint, "mesh000"));
}
