// Server-side pictures of one bin of a plan: an isometric view (from +x, +y, +z: the right,
// front and top faces show), boxes in painter's order (painter_order.h) with three shaded faces
// and outlines, a colour per SKU, the bin's outline, a title line and a legend. Two outputs from
// one drawing: SVG text and PNG bytes (OpenCV, inside raster.cpp only).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/status.h"

namespace jp::render {

// A placement as a plan states it, in the plan's units: back-left-bottom corner and extents.
struct SceneBox {
  std::string sku;
  std::int64_t unit = 0;
  std::array<double, 3> position{};
  std::array<double, 3> size{};
  int sequence = 0;
};

// One bin of a plan, as drawn.
struct Scene {
  std::array<double, 3> bin_size{};
  std::string title;            // e.g. "PO-7 · bin 1 of 3" (plain text; the renderer escapes it)
  std::vector<SceneBox> boxes;  // any order; `sequence` decides which ones a step shows
};

enum class Format { kSvg, kPng };

// Documented bounds (README "Pictures", openapi.yaml).
inline constexpr int kMinWidth = 64;
inline constexpr int kMaxWidth = 4096;
inline constexpr int kMaxHeight = 4096;  // a tall bin is scaled down to fit
inline constexpr int kDefaultWidth = 800;
// Below this width the picture has no title or legend (the text would not be legible).
inline constexpr int kMinTextWidth = 240;
inline constexpr int kMaxLegendEntries = 12;
// Placements drawn at most: a bin of more is refused (kInvalidArgument), ?step= can show a part.
// 2·10⁵ (the largest order) renders in seconds (docs/benchmarks.md "Pictures").
inline constexpr std::int64_t kMaxPictureBoxes = 200'000;

// A picture of more placements draws only the boxes seen at some point of a half-pixel grid
// (render.cpp SeenBoxes): in a full bin most boxes are hidden, and ordering and drawing them
// would cost seconds and megabytes of SVG for nothing.
inline constexpr std::int64_t kCullAbove = 1000;

struct PictureOptions {
  int width = kDefaultWidth;  // px, in [kMinWidth, kMaxWidth]; the height follows the view
  std::int64_t step = -1;     // the first `step` placements in sequence order; < 0: all
};

// The picture, or kInvalidArgument for a width or step out of range (the message says which)
// or a bin of more than kMaxPictureBoxes placements to draw.
Result<std::string> RenderPicture(const Scene& scene, const PictureOptions& options, Format format);

// The fill colour of a SKU: a hue from a stable hash (FNV-1a) of its bytes, so the same SKU has
// the same colour in every picture and every build. 0xRRGGBB.
std::uint32_t SkuColour(const std::string& sku);

}  // namespace jp::render
