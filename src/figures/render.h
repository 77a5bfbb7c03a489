#pragma once
// Mesh renders for the paper's figures (fig:field-channels and later): one mesh coloured per vertex
// by a scalar field, drawn by Open3D's legacy OpenGL Visualizer into a hidden window.
//
// Open3D 0.16.1 (Debian) has no headless/EGL path, so rendering needs an X display. When DISPLAY
// is unset, the first render starts a private Xvfb for the lifetime of the process (see
// ensure_display); nothing else is required of the caller. Open3D's own log lines are silenced
// during a render unless PR_OPEN3D_VERBOSE is set in the environment.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

// An 8-bit RGB raster, row-major from the top-left pixel, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  std::uint8_t* pixel(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
};

struct RenderOptions {
  int width = 480, height = 480;
  // Direction from the mesh towards the camera: {0,0,1} looks at the mesh from +z down the -z axis.
  Eigen::Vector3d view_direction{0, 0, 1};
  Eigen::Vector3d up{0, 1, 0};       // screen-up; made orthogonal to view_direction
  std::string colormap = "viridis";  // see colormap_names()
  // Colour range; NAN = robust data range (1st and 99th percentile of the values).
  double vmin = NAN, vmax = NAN;
  Eigen::Vector3d background{1, 1, 1};
  // Fraction of the shorter image side spanned by the mesh's projected extent (the rest is margin).
  double fill = 0.92;
  // Diffuse headlight with this ambient floor; false = unlit, pixels show the exact colormap colour.
  bool shading = true;
  double ambient = 0.3;
};

// Names accepted by RenderOptions::colormap and colormap_color.
std::vector<std::string> colormap_names();

// Colour of a colormap at t in [0,1] (clamped), RGB in [0,1]. Throws InvalidInputError for an
// unknown name.
Eigen::Vector3d colormap_color(const std::string& colormap, double t);

// The colour range a render uses: options.vmin/vmax where given, else the 1st/99th percentile.
// A constant field gives vmin == vmax (rendered with the colormap's middle colour).
void resolve_value_range(const Vec& values, const RenderOptions& options, double& vmin, double& vmax);

// Per-vertex colours of `values` (one row per vertex, RGB in [0,1]) after resolve_value_range.
Eigen::MatrixX3d field_colors(const Vec& values, const RenderOptions& options);

// Renders `mesh` coloured by `values` (one value per vertex) with smooth shading, seen along
// options.view_direction through an orthographic camera fitted to the mesh's projected extent.
// Throws InvalidInputError on mismatched sizes or non-finite values, ExternalToolError when no
// display can be had or Open3D fails to create its window.
Image render_scalar_field(const TriMesh& mesh, const Vec& values, const RenderOptions& options);

// Makes an X display available to this process: keeps a set DISPLAY, otherwise starts
// `Xvfb -displayfd` (which picks a free display number and reports when it accepts connections),
// sets DISPLAY, and stops the server at exit. Idempotent and thread-safe; render_scalar_field
// calls it. Throws ExternalToolError if Xvfb is missing and DISPLAY is unset.
void ensure_display();

}  // namespace pr
