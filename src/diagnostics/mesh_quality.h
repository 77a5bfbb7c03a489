#pragma once
// Per-vertex mesh-quality proxies (tab:mechanism-probes, "Negative heat values": does the sign of
// the raw Eq. 1 response follow bad triangles?) and the Pearson correlation used to compare them.
#include <string>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

struct VertexQuality {
  Vec valence_deviation;  // |valence − 6|: distance from the regular interior valence
  Vec edge_length_cv;     // population std / mean of the incident edge lengths
  Vec aspect_ratio;       // mean over incident faces of l_max·perimeter / (4√3·area): 1 = equilateral
  Vec vertex_area;        // barycentric lumped area Σ A_f / 3 over incident faces
};

// Throws InvalidInputError on an empty mesh, an out-of-range face index or a zero-area face
// (its aspect ratio is undefined).
VertexQuality vertex_quality(const TriMesh& mesh);

// The proxies by name, in reporting order: valence_deviation, edge_length_cv, aspect_ratio,
// vertex_area.
const std::vector<std::string>& vertex_quality_names();
const Vec& vertex_quality_column(const VertexQuality& quality, const std::string& name);

// Pearson correlation of two equal-length samples; 0 when either is constant (no linear relation
// can be measured). Throws InvalidInputError on a length mismatch or fewer than two samples.
double pearson_correlation(const Vec& x, const Vec& y);

}  // namespace pr
