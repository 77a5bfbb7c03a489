#pragma once
// Lifted view features (paper, "Foundation-Feature Probe", tab:foundation-probe): render a mesh from
// a fixed ring of views, attach a feature to every covered pixel, and splat the pixel features back
// to the mesh vertices. The "normal lift" baseline uses the rendered surface normal in camera
// coordinates as the 3-channel pixel feature; DINOv2 features are lifted elsewhere and read from
// .npy files (lift/npy.h), because the weights cannot be downloaded on these machines.
//
// Camera placement (deterministic, `views` = n cameras, default 8):
//   - centre c = area-weighted centroid, radius R = max_v |v - c| (the bounding sphere about c);
//   - camera k looks at c from the direction d_k = (cos e sin a_k, sin e, cos e cos a_k) with
//     azimuth a_k = 2π(k + 1/2)/n and elevation e = +elevation for even k, -elevation for odd k
//     (a zig-zag ring: for n = 8, azimuths 22.5°, 67.5°, ..., alternately 30° above and below the
//     equator, so tops and undersides are both seen); world up = +y (FAUST / SMPL convention);
//   - orthographic projection of the square [-margin·R, margin·R]² onto resolution² pixels (224²
//     like a DINOv2 input), so every view frames the whole mesh and the scale drops out.
// Camera coordinates: x = right, y = up, z = towards the camera (OpenGL style); a visible
// outward-facing surface has n_z > 0.
//
// Rasterisation: our own z-buffer rasteriser on the CPU in double precision, rather than Open3D's
// RaycastingScene (Embree): with Embree, which of two triangles wins a ray through their shared edge
// depends on the BVH build, which is multi-threaded, so the result could depend on the thread count.
// Here a pixel centre is covered when all three barycentrics are >= 0; the nearest depth wins and a
// depth tie keeps the lower face index. No culling: a back face wins when it is nearest (open meshes).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

struct LiftOptions {
  int views = 8;                  // paper: "render each FAUST-Reg mesh from eight views"
  int resolution = 224;           // pixels per side (DINOv2-small's 224×224 input)
  double elevation_degrees = 30;  // ± elevation of the zig-zag ring
  double margin = 1.05;           // half image width = margin · bounding radius
  bool operator==(const LiftOptions&) const = default;  // repro/descriptor_families.h round-trip
};

struct LiftCamera {
  Eigen::Matrix3d rotation;  // rows: right, up, back (towards the camera); p_cam = rotation (p - centre)
  Eigen::Vector3d centre;
  double half_extent = 1;  // world units from the image centre to its border
  int resolution = 224;
};

// The `options.views` cameras around the mesh, as documented above.
std::vector<LiftCamera> lift_cameras(const TriMesh& mesh, const LiftOptions& options);

// One rendered view. Pixel p = row · resolution + column, row 0 at the top.
struct ViewRaster {
  int resolution = 0;
  std::vector<int> face;      // hit face per pixel, -1 = background
  Mat barycentric;            // #pixels×3 weights of the face's corners F(f, 0..2) (0 on background)
  std::vector<double> depth;  // camera z of the hit (larger = nearer), -inf on background
  int covered_pixels() const;
};
ViewRaster rasterize(const TriMesh& mesh, const LiftCamera& camera);

// Area-weighted vertex normals (unit length; zero for isolated vertices).
Eigen::MatrixX3d vertex_normals(const TriMesh& mesh);
// Per-pixel rendered normal in camera coordinates: the barycentric interpolation of the vertex
// normals, renormalised (smooth shading). #pixels×3, zero on background.
Mat render_normals(const TriMesh& mesh, const LiftCamera& camera, const ViewRaster& raster);

struct LiftStats {
  int seen_vertices = 0;     // received a pixel splat
  int neighbour_filled = 0;  // filled by the mean of already-filled neighbours
  int mean_filled = 0;       // no filled vertex reachable: the mean over seen vertices
};

// Lifting: each covered pixel's feature row is splatted to its face's three vertices with the
// barycentric weights, summed over all views, and divided by each vertex's total weight. Vertices
// no pixel lands on (hidden, or inside a sub-pixel triangle) are filled in rounds: each round gives
// every unfilled vertex with a filled edge neighbour the mean of those neighbours (values from the
// previous round only, so the result does not depend on vertex order); vertices no round reaches
// (components never seen) get the mean over the seen vertices. pixel_features[k] is #pixels×c.
Mat lift_pixel_features(const TriMesh& mesh, const std::vector<ViewRaster>& rasters,
                        const std::vector<Mat>& pixel_features, LiftStats* stats = nullptr);

// The normal lift: #V×3 lifted camera-space normals over the views of `options`.
Mat lifted_normals(const TriMesh& mesh, const LiftOptions& options, LiftStats* stats = nullptr);

}  // namespace pr
