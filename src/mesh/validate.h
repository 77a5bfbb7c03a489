#pragma once
// Input validation. A mesh either passes (possibly after documented clean-up) or is rejected with
// a one-line reason that names its source, e.g.
//   "data/raw/x.off: face 12 repeats vertex 40".
#include <string>
#include <vector>

#include "mesh/trimesh.h"

namespace pr {

enum class ComponentPolicy {
  refuse,        // several connected components -> MeshError
  keep_largest,  // keep the component with the largest surface area, warn about the rest
};

struct ValidationOptions {
  ComponentPolicy components = ComponentPolicy::keep_largest;
  // A face is degenerate when its area is below this fraction of the mean face area.
  double degenerate_area_fraction = 1e-12;
};

struct ValidationReport {
  int removed_unreferenced_vertices = 0;
  int removed_component_vertices = 0;
  int removed_component_faces = 0;
  int component_count = 1;
  // Input vertex of every output vertex, ascending (0..#V-1 when nothing was removed): the row
  // map from a cleaned mesh back to the file it came from.
  std::vector<int> kept_vertices;
  std::vector<std::string> warnings;
};

// Rejects (MeshError): empty mesh, NaN/inf coordinates, out-of-range or repeated face indices,
// duplicate faces, zero-area faces, non-manifold edges (> 2 faces), non-manifold vertices
// (the faces around a vertex form more than one fan), several components under `refuse`.
// Cleans (with a warning): unreferenced vertices, extra components under `keep_largest`.
ValidationReport validate_mesh(TriMesh& mesh, const std::string& source,
                               const ValidationOptions& options = {});

}  // namespace pr
