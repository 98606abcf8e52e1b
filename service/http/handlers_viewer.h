// GET /viewer/ (the browser 3D viewer's page, web/) and GET /viewer/{asset}: its bundle, static
// files embedded in the binary at build time (web/viewer.cmake), and cell-<name>.json, a
// reference cell's document (for drawing an execution's arm). Served without a key: they hold
// no tenant's data (the page fetches plans from /v1 with the key given in its URL fragment).
#pragma once

#include <span>
#include <string_view>

#include "service/http/http_message.h"

namespace jp::service {

// One embedded file of web/'s build output ("index.html", "viewer-<hash>.js").
struct ViewerAsset {
  std::string_view name;
  std::string_view bytes;
};

// Defined by the generated viewer_embed_data.cpp; empty when the build had no Node.js.
std::span<const ViewerAsset> ViewerAssets();

// Longest asset name the route accepts; longer ones are 404 without a lookup.
inline constexpr std::size_t kMaxViewerAssetName = 128;

// `request.path` tells "/viewer" (redirected to "/viewer/", so the page's relative URLs resolve)
// from "/viewer/"; `asset` is the decoded last segment, empty for the page itself.
HttpResponse HandleViewer(const HttpRequest& request, const std::string& asset);

}  // namespace jp::service
