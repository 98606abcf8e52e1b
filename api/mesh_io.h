// items[].shape.mesh: an inline base64 STL, OBJ or PLY file decoded into the core's plain
// triangle list (core/shape/voxelize.h). OpenSSL decodes the base64, CGAL's IO parses the file
// from memory (mesh_io.cpp only holds the CGAL headers).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/model/status.h"
#include "core/shape/voxelize.h"

namespace jp::api {

// Documented bounds (README "Limits"): the decoded file's bytes; triangles: kMaxMeshTriangles.
inline constexpr std::size_t kMaxMeshBytes = 8u << 20;

// Strict base64 (RFC 4648 alphabet, padding, whitespace-free); nullopt-like failure as Status.
Result<std::string> DecodeBase64(std::string_view text);
// `format` is "stl" (ASCII or binary), "obj" or "ply"; polygons are fanned into triangles.
Result<TriangleMesh> ParseMesh(std::string_view format, const std::string& bytes);

}  // namespace jp::api
