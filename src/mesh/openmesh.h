#pragma once
// TriMesh <-> OpenMesh, for the algorithms the library takes from OpenMesh (quadric decimation,
// Loop subdivision). Only targets that link OpenMeshCore include this header.
// docs/design.md#toolchain-notes: MeshIO.hh must come before any OpenMesh kernel header.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <string>

#include "mesh/trimesh.h"

namespace pr {

// Double-precision points: the default OpenMesh traits are float, which would round the vertices.
struct OpenMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OpenMeshTriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

// Vertex v becomes vertex handle v and face f face handle f. A face OpenMesh refuses (non-manifold
// input) is a MeshError naming `source` and the face.
OpenMeshTriMesh to_openmesh(const TriMesh& mesh, const std::string& source);

// Vertices and faces in handle order (call garbage_collection() first after deletions), each face's
// vertices in OpenMesh's circulation order, which starts where to_openmesh's face started.
TriMesh from_openmesh(const OpenMeshTriMesh& mesh);

}  // namespace pr
