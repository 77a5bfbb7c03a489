// Figure machinery: Open3D renders of scalar fields (under a private Xvfb when DISPLAY is unset),
// cairo panel grids, gnuplot line and bar plots.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "core/fs.h"
#include "figures/figure.h"
#include "figures/render.h"
#include "test_meshes.h"

namespace {

namespace fs = std::filesystem;

bool is_background(const pr::Image& image, int x, int y, const Eigen::Vector3d& background) {
  const std::uint8_t* p = image.pixel(x, y);
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(p[c]) - int(std::lround(background(c) * 255))) > 1) return false;
  return true;
}

// Largest per-channel difference between a pixel and a colour in [0,1].
int colour_distance(const std::uint8_t* p, const Eigen::Vector3d& colour) {
  int worst = 0;
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(int(p[c]) - int(std::lround(colour(c) * 255))));
  return worst;
}

std::pair<int, int> png_size(const std::string& bytes) {
  auto be32 = [&](std::size_t at) {
    return (int(std::uint8_t(bytes[at])) << 24) | (int(std::uint8_t(bytes[at + 1])) << 16) |
           (int(std::uint8_t(bytes[at + 2])) << 8) | int(std::uint8_t(bytes[at + 3]));
  };
  return {be32(16), be32(20)};  // IHDR follows the 8-byte signature and the chunk header
}

const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "figures_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

pr::Vec coordinate(const pr::TriMesh& mesh, int axis) { return mesh.V.col(axis); }

}  // namespace

TEST_CASE("colormaps: endpoints, clamping and unknown names") {
  const Eigen::Vector3d low = pr::colormap_color("viridis", 0.0), high = pr::colormap_color("viridis", 1.0);
  CHECK(low.isApprox(Eigen::Vector3d(0x44, 0x01, 0x54) / 255.0));
  CHECK(high.isApprox(Eigen::Vector3d(0xfd, 0xe7, 0x25) / 255.0));
  CHECK(pr::colormap_color("viridis", 7.0).isApprox(high));
  CHECK(pr::colormap_color("viridis", -3.0).isApprox(low));
  for (const auto& name : pr::colormap_names()) CHECK_NOTHROW(pr::colormap_color(name, 0.5));
  CHECK_THROWS_AS(pr::colormap_color("jet", 0.5), pr::InvalidInputError);
}

TEST_CASE("value range: robust percentiles unless given") {
  pr::Vec values = pr::Vec::LinSpaced(101, 0.0, 100.0);
  values(100) = 1e6;  // one outlier must not stretch the colour range
  pr::RenderOptions options;
  double vmin = 0, vmax = 0;
  pr::resolve_value_range(values, options, vmin, vmax);
  CHECK(vmin == doctest::Approx(1.0));
  CHECK(vmax == doctest::Approx(99.0));
  options.vmin = -5;
  options.vmax = 5;
  pr::resolve_value_range(values, options, vmin, vmax);
  CHECK(vmin == -5);
  CHECK(vmax == 5);
  values(3) = NAN;
  CHECK_THROWS_AS(pr::resolve_value_range(values, options, vmin, vmax), pr::InvalidInputError);
}

TEST_CASE("render: unit sphere coloured by z, seen from +z") {
  const pr::TriMesh sphere = pr::test::icosphere(4);
  pr::RenderOptions options;  // 480×480, viridis, white background, shaded
  const pr::Image image = pr::render_scalar_field(sphere, coordinate(sphere, 2), options);
  REQUIRE(image.width == 480);
  REQUIRE(image.height == 480);
  REQUIRE(image.rgb.size() == 480u * 480u * 3u);

  // The centre faces the camera and the headlight: exactly the colour of the top of the range.
  CHECK(colour_distance(image.pixel(240, 240), pr::colormap_color("viridis", 1.0)) <= 3);
  for (auto [x, y] : {std::pair{0, 0}, {479, 0}, {0, 479}, {479, 479}})
    CHECK(is_background(image, x, y, options.background));

  // Silhouette: a disc spanning `fill` of the image, filling π/4 of its bounding square.
  int covered = 0, x0 = image.width, x1 = -1, y0 = image.height, y1 = -1;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!is_background(image, x, y, options.background)) {
        ++covered;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  REQUIRE(covered > 0);
  const double side = options.fill * image.width;
  CHECK(x1 - x0 + 1 == doctest::Approx(side).epsilon(0.02));
  CHECK(y1 - y0 + 1 == doctest::Approx(side).epsilon(0.02));
  CHECK((x0 + x1) / 2.0 == doctest::Approx(239.5).epsilon(0.01));
  CHECK((y0 + y1) / 2.0 == doctest::Approx(239.5).epsilon(0.01));
  const double fraction = covered / (double(x1 - x0 + 1) * (y1 - y0 + 1));
  CHECK(fraction == doctest::Approx(M_PI / 4).epsilon(0.02));

  // Smooth shading: the rim is darker than the centre (the headlight grazes it).
  const std::uint8_t* rim = image.pixel(x0 + 3, 240);
  CHECK(int(rim[0]) + rim[1] + rim[2] <
        int(image.pixel(240, 240)[0]) + image.pixel(240, 240)[1] + image.pixel(240, 240)[2]);
}

TEST_CASE("render: image axes follow right = up × view and up") {
  const pr::TriMesh sphere = pr::test::icosphere(3);
  pr::RenderOptions options;
  options.width = 200;
  options.height = 160;  // non-square: fitting uses the shorter side
  options.shading = false;
  options.vmin = -0.7;  // points sampled below lie beyond ±0.7 on the axis: exactly the end colours
  options.vmax = 0.7;
  const Eigen::Vector3d high = pr::colormap_color("viridis", 1.0), low = pr::colormap_color("viridis", 0.0);
  const pr::Image by_x = pr::render_scalar_field(sphere, coordinate(sphere, 0), options);
  CHECK(colour_distance(by_x.pixel(100 + 66, 80), high) <= 3);  // +x is to the right
  CHECK(colour_distance(by_x.pixel(100 - 66, 80), low) <= 3);
  const pr::Image by_y = pr::render_scalar_field(sphere, coordinate(sphere, 1), options);
  CHECK(colour_distance(by_y.pixel(100, 80 - 66), high) <= 3);  // row 0 is the top of the image
  CHECK(colour_distance(by_y.pixel(100, 80 + 66), low) <= 3);
  // Seen from -x with up = z: the +z pole is at the top, and the fit spans fill × the shorter side.
  options.view_direction = {-1, 0, 0};
  options.up = {0, 0, 1};
  const pr::Image side = pr::render_scalar_field(sphere, coordinate(sphere, 2), options);
  int top = side.height, bottom = -1;
  for (int y = 0; y < side.height; ++y)
    if (!is_background(side, 100, y, options.background))
      top = std::min(top, y), bottom = std::max(bottom, y);
  CHECK(bottom - top + 1 == doctest::Approx(options.fill * 160).epsilon(0.03));
  CHECK(colour_distance(side.pixel(100, top + 4), high) <= 3);
}

TEST_CASE("render: a constant field renders one colour") {
  const pr::TriMesh sphere = pr::test::icosphere(3);
  pr::RenderOptions options;
  options.width = options.height = 160;
  options.shading = false;
  options.background = {0, 0, 0};
  const pr::Image image =
      pr::render_scalar_field(sphere, pr::Vec::Constant(sphere.num_vertices(), 3.5), options);
  std::set<std::array<int, 3>> colours;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!is_background(image, x, y, options.background)) {
        const std::uint8_t* p = image.pixel(x, y);
        colours.insert({p[0], p[1], p[2]});
      }
  REQUIRE(colours.size() == 1);
  const auto c = *colours.begin();
  const std::uint8_t pixel[3] = {std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2])};
  CHECK(colour_distance(pixel, pr::colormap_color("viridis", 0.5)) <= 1);
}

TEST_CASE("render: bad input is rejected") {
  const pr::TriMesh sphere = pr::test::icosphere(1);
  pr::RenderOptions options;
  CHECK_THROWS_AS(pr::render_scalar_field(sphere, pr::Vec::Zero(3), options), pr::InvalidInputError);
  options.colormap = "nope";
  CHECK_THROWS_AS(pr::render_scalar_field(sphere, pr::Vec::Zero(sphere.num_vertices()), options),
                  pr::InvalidInputError);
}

TEST_CASE("panel grid: PDF and PNG of the same layout, deterministic, atomic") {
  const fs::path dir = scratch_dir("grid");
  std::vector<pr::Panel> panels;
  for (int i = 0; i < 3; ++i) {
    pr::Panel panel;
    panel.title = "panel " + std::to_string(i);
    panel.image.width = 120;
    panel.image.height = 90;
    panel.image.rgb.assign(120 * 90 * 3, 0);
    for (int p = 0; p < 120 * 90; ++p)
      panel.image.rgb[3 * p + static_cast<std::size_t>(i)] = 200;  // red, green, blue
    panels.push_back(panel);
  }
  const pr::ColorbarSpec colorbar{"viridis", -1.0, 2.5, "heat response"};
  pr::write_panel_grid(dir / "grid", panels, 2, "three flat panels", &colorbar);

  const std::string pdf = pr::read_file(dir / "grid.pdf"), png = pr::read_file(dir / "grid.png");
  CHECK(pdf.size() > 1000);
  CHECK(pdf.rfind("%PDF", 0) == 0);
  REQUIRE(png.rfind(kPngSignature, 0) == 0);
  const auto [width, height] = pr::panel_grid_size(panels, 2, true, true);
  CHECK(png_size(png) == std::pair{width, height});
  CHECK(width > 2 * 120);  // two columns plus the colour bar
  CHECK(height > 2 * 90);  // two rows
  CHECK(width < 2 * 120 + 250);
  CHECK(height < 2 * 90 + 150);

  // Each panel appears whole in the PNG.
  const pr::Image decoded = pr::decode_png(png);
  for (int i = 0; i < 3; ++i) {
    int matching = 0;
    for (int p = 0; p < decoded.width * decoded.height; ++p) {
      const std::uint8_t* q = decoded.rgb.data() + 3 * p;
      matching += q[i] == 200 && q[(i + 1) % 3] == 0 && q[(i + 2) % 3] == 0;
    }
    CHECK(matching == 120 * 90);
  }

  pr::write_panel_grid(dir / "again", panels, 2, "three flat panels", &colorbar);
  CHECK(pr::read_file(dir / "again.pdf") == pdf);
  CHECK(pr::read_file(dir / "again.png") == png);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    CHECK(entry.path().string().find(".tmp.") == std::string::npos);
  }
  CHECK(files == 4);
  CHECK_THROWS_AS(pr::write_panel_grid(dir / "none", {}, 2, ""), pr::InvalidInputError);
}

TEST_CASE("panel grid of renders (fig:field-channels shape)") {
  const pr::TriMesh sphere = pr::test::icosphere(3);
  pr::RenderOptions options;
  options.width = options.height = 200;
  std::vector<pr::Panel> panels;
  for (int axis = 0; axis < 3; ++axis)
    panels.push_back({pr::render_scalar_field(sphere, coordinate(sphere, axis), options),
                      std::string("xyz").substr(axis, 1)});
  const fs::path dir = scratch_dir("renders");
  const pr::ColorbarSpec colorbar{"viridis", -1.0, 1.0, "coordinate"};
  pr::write_panel_grid(dir / "coords", panels, 3, "unit sphere coloured by x, y, z (view +z)", &colorbar);
  CHECK(png_size(pr::read_file(dir / "coords.png")) == pr::panel_grid_size(panels, 3, true, true));
}

TEST_CASE("line plot: PDF, PNG and the data as CSV") {
  const fs::path dir = scratch_dir("line");
  pr::PlotSpec spec;
  spec.title = "mAP vs. noise (it's a test_title)";
  spec.x_label = "noise sigma";
  spec.y_label = "mAP";
  spec.series = {{"DGM_fair", {0.0, 0.01, 0.02}, {0.9, 0.8, 0.55}},
                 {"HKS, native", {0.0, 0.01, 0.02}, {0.7, 0.65, 0.6}}};
  pr::write_line_plot(dir / "plot", spec);
  CHECK(pr::read_file(dir / "plot.pdf").rfind("%PDF", 0) == 0);
  const std::string png = pr::read_file(dir / "plot.png");
  REQUIRE(png.rfind(kPngSignature, 0) == 0);
  CHECK(png_size(png) == std::pair{spec.width, spec.height});

  std::istringstream csv(pr::read_file(dir / "plot.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "series,x,y");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  REQUIRE(rows.size() == 6);
  CHECK(rows[0] == "DGM_fair,0,0.90000000000000002");
  CHECK(rows[5] == "\"HKS, native\",0.02,0.59999999999999998");
  for (const auto& entry : fs::directory_iterator(dir))
    CHECK(entry.path().string().find(".tmp.") == std::string::npos);

  pr::PlotSpec bad = spec;
  bad.series[0].y.pop_back();
  CHECK_THROWS_AS(pr::write_line_plot(dir / "bad", bad), pr::InvalidInputError);
  CHECK_FALSE(fs::exists(dir / "bad.pdf"));
}

TEST_CASE("bar plot: grouped bars per panel, CSV of every bar") {
  const fs::path dir = scratch_dir("bars");
  pr::BarPlotSpec spec;
  spec.title = "native vs. fair protocol";
  spec.y_label = "mAP";
  spec.panels = {{"SHREC'19", {"DGM", "HKS", "WKS"}, {"native", "fair"}, {{0.8, 0.6, 0.5}, {0.7, 0.62, NAN}}},
                 {"FAUST", {"DGM", "HKS", "WKS"}, {"native", "fair"}, {{0.9, 0.7, 0.6}, {0.85, 0.66, 0.58}}}};
  pr::write_bar_plot(dir / "bars", spec);
  CHECK(pr::read_file(dir / "bars.pdf").rfind("%PDF", 0) == 0);
  const std::string png = pr::read_file(dir / "bars.png");
  REQUIRE(png.rfind(kPngSignature, 0) == 0);
  CHECK(png_size(png) == std::pair{840, 440});
  std::istringstream csv(pr::read_file(dir / "bars.csv"));
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  CHECK(line == "panel,category,series,value");
  std::string last;
  while (std::getline(csv, line)) ++rows, last = line;
  CHECK(rows == 12);
  CHECK(last == "FAUST,WKS,fair,0.57999999999999996");

  pr::BarPlotSpec bad = spec;
  bad.panels[1].values[1].pop_back();
  CHECK_THROWS_AS(pr::write_bar_plot(dir / "bad", bad), pr::InvalidInputError);
}
