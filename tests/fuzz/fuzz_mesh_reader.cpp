// Fuzz target: load_mesh (reader + validation) on one file format, chosen at compile time by
// PR_FUZZ_MESH_EXTENSION (".off", ".ply" or ".obj"), as `paper_repro` loads every mesh.
#include <exception>

#include "fuzz_input.h"
#include "mesh/io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      pr::fuzz::write_input(std::string("input") + PR_FUZZ_MESH_EXTENSION, pr::fuzz::as_view(data, size));
  try {
    const pr::TriMesh mesh = pr::load_mesh(path);
    // A mesh that passed validation must index only its own vertices.
    if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows())) __builtin_trap();
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
