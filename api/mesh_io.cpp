#include "api/mesh_io.h"

#include <cstdint>
#include <sstream>
#include <vector>

#include <openssl/evp.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

namespace jp::api {

Result<std::string> DecodeBase64(std::string_view text) {
  if (text.size() % 4 != 0)
    return Status::InvalidArgument("must be base64 (length a multiple of 4)");
  if (text.size() / 4 * 3 > kMaxMeshBytes + 2) {
    return Status::InvalidArgument("decodes to more than " + std::to_string(kMaxMeshBytes) +
                                   " bytes");
  }
  std::string out(text.size() / 4 * 3, '\0');
  // EVP_DecodeBlock rejects characters outside the alphabet and counts padding as zero bytes.
  const int n = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(text.data()),
                                static_cast<int>(text.size()));
  if (n < 0) return Status::InvalidArgument("must be base64 (RFC 4648 alphabet)");
  std::size_t pad = 0;
  if (!text.empty() && text.back() == '=') ++pad;
  if (text.size() > 1 && text[text.size() - 2] == '=') ++pad;
  out.resize(static_cast<std::size_t>(n) - pad);
  return out;
}

namespace {

// The property types CGAL's PLY reader can assign to the properties it reads by name; any other
// type trips an assertion, or dereferences null with NDEBUG (PLY_element::assign).
bool PlyTypeFits(const std::string& element, const std::string& name, const std::string& type) {
  if ((element == "vertex" || element == "vertices") &&
      (name == "x" || name == "y" || name == "z")) {
    return type == "float" || type == "float32" || type == "double" || type == "float64";
  }
  if (element == "halfedge" && (name == "source" || name == "target")) {
    return type == "uint" || type == "uint32";
  }
  return true;
}

// CGAL's PLY reader trusts the header it reads: a property before any element indexes an empty
// list (undefined behaviour), a coordinate of another type than it reads is a null pointer, and
// element counts drive its loops (an element without properties reads nothing, so a count of
// 10^18 spins). Found by tests/fuzz/mesh_io_fuzz.cpp. Checked here first, tokenized as CGAL
// does (lines, then whitespace): every property follows an element and has a type CGAL can
// assign, lists have one-byte lengths, every element has a property, and the counts together
// stay within the file's bytes (every item takes at least one byte, in ASCII and binary alike).
Status CheckPlyHeader(const std::string& bytes) {
  std::istringstream in(bytes);
  std::string line;
  std::string element;
  bool in_element = false;
  std::int64_t properties = 0;
  std::uint64_t items = 0;
  auto element_done = [&] { return !in_element || properties > 0; };
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "element") {
      if (!element_done()) return Status::InvalidArgument("has a PLY element without properties");
      std::uint64_t count = 0;
      if (!(words >> element >> count) || count > bytes.size() - items) {
        return Status::InvalidArgument("has PLY element counts beyond the file's size");
      }
      items += count;
      in_element = true;
      properties = 0;
    } else if (keyword == "property") {
      if (!in_element) return Status::InvalidArgument("has a PLY property before any element");
      std::string type, name;
      words >> type >> name;
      if (type == "list") {
        // A list's length is read from the data and sized at once, unchecked: with a 32-bit
        // length one face can ask for gigabytes (and one CGAL cannot read is left
        // uninitialized). One byte bounds it at 255, what mesh writers use.
        if (name != "uchar" && name != "uint8") {
          return Status::InvalidArgument("has a PLY list whose length is not a uchar");
        }
        words >> name >> name;  // list <length type> <item type> <name>
      }
      if (!PlyTypeFits(element, name, type)) {
        return Status::InvalidArgument(
            "has a PLY property of a type its reader cannot take (vertex x, y, z: float or "
            "double; halfedge source, target: uint)");
      }
      ++properties;
    }
  }
  if (!element_done()) return Status::InvalidArgument("has a PLY element without properties");
  return Status::Ok();
}

}  // namespace

Result<TriangleMesh> ParseMesh(std::string_view format, const std::string& bytes) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::istringstream in(bytes, std::ios::in | std::ios::binary);
  bool ok = false;
  // Quiet: CGAL's PLY reader prints to std::cerr by default (its docs say otherwise), and the
  // server's stderr is its JSON log; a hostile file must not write lines into it.
  const auto quiet = CGAL::parameters::verbose(false);
  if (format == "stl") {
    ok = CGAL::IO::read_STL(in, points, polygons, quiet);
  } else if (format == "obj") {
    ok = CGAL::IO::read_OBJ(in, points, polygons, quiet);
  } else if (format == "ply") {
    if (Status header = CheckPlyHeader(bytes); !header.ok()) return header;
    ok = CGAL::IO::read_PLY(in, points, polygons, quiet);
  } else {
    return Status::InvalidArgument("format must be one of stl, obj, ply");
  }
  if (!ok || points.empty() || polygons.empty()) {
    return Status::InvalidArgument("is not a readable " + std::string(format) + " mesh");
  }
  TriangleMesh mesh;
  for (const Point& p : points) mesh.points.push_back({p.x(), p.y(), p.z()});
  for (const auto& poly : polygons) {
    // The readers pass face indices through unchecked (found by tests/fuzz/mesh_io_fuzz.cpp).
    for (std::size_t index : poly) {
      if (index >= points.size()) {
        return Status::InvalidArgument("has a face that refers to a missing vertex");
      }
    }
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      if (static_cast<std::int64_t>(mesh.triangles.size()) >= kMaxMeshTriangles) {
        return Status::InvalidArgument("has more than " + std::to_string(kMaxMeshTriangles) +
                                       " triangles");
      }
      mesh.triangles.push_back(
          {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
    }
  }
  return mesh;
}

}  // namespace jp::api
