#include "service/http/handlers_viewer.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "api/cell_json.h"
#include "executor/cell/reference_cells.h"
#include "service/http/handlers_jobs.h"
#include "service/http/problem.h"
#include "service/http/sha256.h"

namespace jp::service {
namespace {

// Only the file types web/build.mjs writes; any other name is not an asset.
const char* ContentTypeOf(std::string_view name) {
  auto ends_with = [name](std::string_view suffix) {
    return name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  return nullptr;
}

// Names web/build.mjs writes: [A-Za-z0-9._-], not starting with '.', bounded. Anything else (a
// decoded "/" or "..", a NUL) is refused before the lookup, so no name can reach outside the set.
bool PlausibleName(std::string_view name) {
  if (name.empty() || name.size() > kMaxViewerAssetName || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

const ViewerAsset* FindAsset(std::string_view name) {
  for (const ViewerAsset& a : ViewerAssets()) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

// Strong validator of an asset's bytes: computed once per asset, on first use.
const std::string& AssetEtag(const ViewerAsset& asset) {
  static const std::vector<std::string> etags = [] {
    std::vector<std::string> out;
    for (const ViewerAsset& a : ViewerAssets()) {
      std::string tag = Sha256Hex(a.bytes).substr(0, 32);
      out.push_back('"' + tag + '"');
    }
    return out;
  }();
  return etags[static_cast<std::size_t>(&asset - ViewerAssets().data())];
}

// "cell-<name>.json": a reference cell's full document, for drawing the arm of an execution that
// names one (GET /v1/cells/{id} has only stored cells). Built from constants: cacheable.
std::optional<HttpResponse> ReferenceCellDocument(std::string_view asset) {
  constexpr std::string_view kPrefix = "cell-", kSuffix = ".json";
  if (asset.size() <= kPrefix.size() + kSuffix.size() ||
      asset.substr(0, kPrefix.size()) != kPrefix ||
      asset.substr(asset.size() - kSuffix.size()) != kSuffix) {
    return std::nullopt;
  }
  const std::string name(
      asset.substr(kPrefix.size(), asset.size() - kPrefix.size() - kSuffix.size()));
  std::optional<exec::Cell> cell = exec::ReferenceCell(name);
  if (!cell) return Problem(404, "not-found", "no reference cell '" + Echo(name) + "'");
  HttpResponse res;
  res.content_type = "application/json";
  res.body = api::CellToJson(*cell).dump();
  res.SetHeader("Cache-Control", "public, max-age=3600");
  res.SetHeader("X-Content-Type-Options", "nosniff");
  return res;
}

}  // namespace

HttpResponse HandleViewer(const HttpRequest& request, const std::string& asset) {
  if (ViewerAssets().empty()) {
    return Problem(404, "not-found",
                   "the viewer was not built into this binary (the build had no Node.js; "
                   "see web/README.md)");
  }
  if (asset.empty() && (request.path.empty() || request.path.back() != '/')) {
    HttpResponse res;
    res.status = 308;
    res.SetHeader("Location", "/viewer/" + (request.query.empty() ? "" : "?" + request.query));
    return res;
  }
  const std::string name = asset.empty() ? "index.html" : asset;
  auto missing = [&name] {
    return Problem(404, "not-found", "no viewer file '" + Echo(name) + "'");
  };
  if (!PlausibleName(name)) return missing();
  if (std::optional<HttpResponse> cell = ReferenceCellDocument(name)) return std::move(*cell);
  const ViewerAsset* found = FindAsset(name);
  const char* content_type = found ? ContentTypeOf(name) : nullptr;
  if (!content_type) return missing();

  HttpResponse res;
  const std::string& etag = AssetEtag(*found);
  if (IfNoneMatchHits(request.Header("If-None-Match"), etag)) {
    res.status = 304;
  } else {
    res.content_type = content_type;
    res.body = std::string(found->bytes);
  }
  res.SetHeader("ETag", etag);
  // The page names its bundle by content hash (web/build.mjs): the page is revalidated on every
  // load, the bundle never changes under its name.
  res.SetHeader("Cache-Control",
                name == "index.html" ? "no-cache" : "public, max-age=31536000, immutable");
  res.SetHeader("X-Content-Type-Options", "nosniff");
  if (name == "index.html") {
    res.SetHeader("Content-Security-Policy",
                  "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
                  "frame-ancestors 'none'");
  }
  return res;
}

}  // namespace jp::service
