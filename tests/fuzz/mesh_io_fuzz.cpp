// libFuzzer target: mesh files (items[].shape.mesh once base64-decoded). Every input is read as
// STL (ASCII or binary), OBJ and PLY by ParseMesh (CGAL's readers), and what reads becomes an
// inside test (MeshSource: soup repair, manifold and closedness checks), as an order's mesh
// does; the input is also base64-decoded (DecodeBase64). Invariants: triangles index existing
// points, at most kMaxMeshTriangles of them; decoded base64 is at most 3/4 of the text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "api/mesh_io.h"
#include "core/shape/voxelize.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (const char* format : {"stl", "obj", "ply"}) {
    jp::Result<jp::TriangleMesh> mesh = jp::api::ParseMesh(format, bytes);
    if (!mesh.ok()) continue;
    if (static_cast<std::int64_t>(mesh->triangles.size()) > jp::kMaxMeshTriangles) {
      jp::fuzz::Fail("too many triangles", format);
    }
    for (const auto& triangle : mesh->triangles) {
      for (int k : triangle) {
        if (k < 0 || static_cast<std::size_t>(k) >= mesh->points.size()) {
          jp::fuzz::Fail("triangle refers to a missing point", format);
        }
      }
    }
    (void)jp::MeshSource(*mesh);
  }
  jp::Result<std::string> decoded = jp::api::DecodeBase64(bytes);
  if (decoded.ok() && decoded->size() > size / 4 * 3) jp::fuzz::Fail("base64 decodes too long");
  return 0;
}
