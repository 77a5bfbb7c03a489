#pragma once
// The one mesh type of the library: vertex positions and triangle indices, nothing else.
#include <Eigen/Core>

namespace pr {

struct TriMesh {
  Eigen::MatrixX3d V;  // #V×3 vertex positions
  Eigen::MatrixX3i F;  // #F×3 vertex indices, counter-clockwise when seen from outside

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
};

}  // namespace pr
