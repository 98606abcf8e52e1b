#include "api/mesh_io.h"

#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

namespace jp::api {
namespace {

TEST(DecodeBase64, DecodesPaddedTextAndRejectsTheRest) {
  Result<std::string> hello = DecodeBase64("aGVsbG8=");
  ASSERT_TRUE(hello.ok());
  EXPECT_EQ(*hello, "hello");
  Result<std::string> hi = DecodeBase64("aGk=");
  ASSERT_TRUE(hi.ok());
  EXPECT_EQ(*hi, "hi");
  EXPECT_FALSE(DecodeBase64("aGk").ok());   // not a multiple of 4
  EXPECT_FALSE(DecodeBase64("a$k=").ok());  // outside the alphabet
}

// A 20-unit cube: 8 vertices, 12 outward triangles.
constexpr const char* kCubeObj =
    "v 0 0 0\nv 20 0 0\nv 0 20 0\nv 20 20 0\nv 0 0 20\nv 20 0 20\nv 0 20 20\nv 20 20 20\n"
    "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\n"
    "f 3 5 7\nf 2 4 6\nf 4 8 6\n";

TEST(ParseMesh, ReadsObjAndAsciiStl) {
  Result<TriangleMesh> obj = ParseMesh("obj", kCubeObj);
  ASSERT_TRUE(obj.ok()) << obj.status().message();
  EXPECT_EQ(obj->points.size(), 8u);
  EXPECT_EQ(obj->triangles.size(), 12u);
  std::string stl = "solid cube\n";
  for (const auto& t : obj->triangles) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k : t) {
      const auto& p = obj->points[k];
      stl += "vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
             std::to_string(p[2]) + "\n";
    }
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid cube\n";
  Result<TriangleMesh> read = ParseMesh("stl", stl);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->triangles.size(), 12u);
  Result<ShapeSource> solid = MeshSource(*read);
  ASSERT_TRUE(solid.ok()) << solid.status().message();
  EXPECT_TRUE(solid->inside(Vec3(10, 10, 10)));
}

TEST(ParseMesh, RejectsUnknownFormatsAndGarbage) {
  EXPECT_FALSE(ParseMesh("3ds", kCubeObj).ok());
  EXPECT_FALSE(ParseMesh("ply", "not a ply file").ok());
}

// Found by tests/fuzz/mesh_io_fuzz.cpp: CGAL's readers pass face indices through unchecked.
TEST(ParseMesh, RefusesFacesThatReferToMissingVertices) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  Result<TriangleMesh> mesh = ParseMesh("ply", ply);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().message(), "has a face that refers to a missing vertex");
  EXPECT_FALSE(ParseMesh("obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").ok());
  EXPECT_TRUE(ParseMesh("obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").ok());
}

// Found by tests/fuzz/mesh_io_fuzz.cpp: CGAL's PLY reader indexes its element list before any
// element exists (undefined behaviour) and loops over element counts it never checks.
TEST(ParseMesh, RefusesPlyHeadersCgalCannotRead) {
  const std::string properties = "property float x\nproperty float y\nproperty float z\n";
  const std::string faces =
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
      "0\n3 0 1 2\n";
  const std::string ok = "ply\nformat ascii 1.0\nelement vertex 3\n" + properties + faces;
  ASSERT_TRUE(ParseMesh("ply", ok).ok()) << ParseMesh("ply", ok).status().message();
  Result<TriangleMesh> early =
      ParseMesh("ply", "ply\nformat ascii 1.0\n" + properties + "element vertex 3\n" + faces);
  ASSERT_FALSE(early.ok());
  EXPECT_EQ(early.status().message(), "has a PLY property before any element");
  Result<TriangleMesh> huge = ParseMesh(
      "ply", "ply\nformat ascii 1.0\nelement vertex 99999999999999\n" + properties + faces);
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().message(), "has PLY element counts beyond the file's size");
  EXPECT_FALSE(
      ParseMesh("ply", "ply\nformat ascii 1.0\nelement vertex -1\n" + properties + faces).ok());
  Result<TriangleMesh> empty = ParseMesh(
      "ply", "ply\nformat ascii 1.0\nelement nothing 99\nelement vertex 3\n" + properties + faces);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().message(), "has a PLY element without properties");
  // A coordinate CGAL cannot assign to a double: an assertion, or with NDEBUG a null pointer
  // (a crash of the server on POST /v1/orders with such a mesh).
  for (const char* y : {"property int32 y\n", "property list uchar float y\n"}) {
    Result<TriangleMesh> typed =
        ParseMesh("ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n" +
                             std::string(y) + "property float z\n" + faces);
    ASSERT_FALSE(typed.ok()) << y;
    EXPECT_NE(typed.status().message().find("of a type its reader cannot take"), std::string::npos);
  }
  EXPECT_TRUE(ParseMesh("ply",
                        "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\n"
                        "property float64 y\nproperty float32 z\n" +
                            faces)
                  .ok());
  EXPECT_FALSE(ParseMesh("ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + properties +
                                    "element halfedge 1\nproperty float source\n" + faces)
                   .ok());
  // A 32-bit list length sizes a buffer from the data: "4000000000 0 1 2" asked for 16 GB.
  Result<TriangleMesh> wide = ParseMesh(
      "ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + properties +
                 "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 "
                 "0\n0 1 0\n4000000000 0 1 2\n");
  ASSERT_FALSE(wide.ok());
  EXPECT_EQ(wide.status().message(), "has a PLY list whose length is not a uchar");
}

// Found by tests/fuzz/mesh_io_fuzz.cpp: CGAL's PLY reader writes its complaints to std::cerr,
// which is the server's JSON log.
TEST(ParseMesh, WritesNothingOnStandardError) {
  std::ostringstream captured;
  std::streambuf* saved = std::cerr.rdbuf(captured.rdbuf());
  for (const char* format : {"stl", "obj", "ply"}) {
    EXPECT_FALSE(ParseMesh(format, "not a mesh\n").ok());
    EXPECT_FALSE(ParseMesh(format, "ply\nformat ascii 9\n").ok());
  }
  std::cerr.rdbuf(saved);
  EXPECT_EQ(captured.str(), "");
}

TEST(ParseMesh, TheObjCubeRoundTripsThroughBase64) {
  Result<std::string> bytes = DecodeBase64(
      "diAwIDAgMAp2IDIwIDAgMAp2IDAgMjAgMAp2IDIwIDIwIDAKdiAwIDAgMjAKdiAyMCAwIDIwCnYgMCAyMCAyMAp2IDIw"
      "IDIwIDIwCmYgMSAzIDIKZiAyIDMgNApmIDUgNiA3CmYgNiA4IDcKZiAxIDIgNQpmIDIgNiA1CmYgMyA3IDQKZiA0IDcg"
      "OApmIDEgNSAzCmYgMyA1IDcKZiAyIDQgNgpmIDQgOCA2Cg==");
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(*bytes, kCubeObj);
}

}  // namespace
}  // namespace jp::api
