#include "service/render/render.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "service/render/drawing.h"
#include "service/render/painter_order.h"

namespace jp::render {
namespace {

using Point3 = std::array<double, 3>;

// Isometric projection along (1, 1, 1), y down: the view painter_order.h orders for.
const double kCos30 = std::sqrt(3.0) / 2;
Pixel Project(const Point3& p) { return {(p[0] - p[1]) * kCos30, (p[0] + p[1]) * 0.5 - p[2]}; }

Rgb FromHex(std::uint32_t c) {
  return {std::uint8_t(c >> 16), std::uint8_t(c >> 8), std::uint8_t(c)};
}

Rgb Shade(Rgb c, double f) {
  auto s = [f](std::uint8_t v) { return std::uint8_t(std::clamp(std::lround(v * f), 0L, 255L)); };
  return {s(c.r), s(c.g), s(c.b)};
}

const Rgb kBinLine{120, 120, 120};
const Rgb kBinNearLine{190, 190, 190};  // in front of the load: light, so it does not cut boxes
const Rgb kFloor{236, 236, 236};
const Rgb kText{30, 30, 30};
constexpr double kTopShade = 1.0, kRightShade = 0.82, kFrontShade = 0.66, kEdgeShade = 0.35;

// Text drawn in a legend cell: at most this many characters, then "...".
constexpr std::size_t kMaxLegendChars = 24;

// Characters (UTF-8 code points) of a string, to estimate text widths.
std::size_t CodePoints(const std::string& s) {
  return std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; });
}

std::string Shortened(const std::string& s, std::size_t max_chars) {
  if (CodePoints(s) <= max_chars) return s;
  std::size_t chars = 0, i = 0;
  for (; i < s.size(); ++i) {
    if ((s[i] & 0xC0) != 0x80 && ++chars > max_chars - 3) break;
  }
  return s.substr(0, i) + "...";
}

// The layout's text widths are estimated (the SVG's font is the viewer's): 0.62 em a character.
double TextWidth(const std::string& s, double font_px) { return 0.62 * font_px * CodePoints(s); }

class Painter {
 public:
  Painter(double scale, Pixel offset) : scale_(scale), offset_(offset) {}

  Pixel At(const Point3& p) const {
    Pixel q = Project(p);
    return {offset_.x + q.x * scale_, offset_.y + q.y * scale_};
  }
  // The point of the floor plane z = 0 that projects to pixel `q` (At's inverse there).
  Point3 OnFloor(Pixel q) const {
    const double u = (q.x - offset_.x) / scale_ / kCos30, v = (q.y - offset_.y) / scale_;
    return {(u + 2 * v) / 2, (2 * v - u) / 2, 0};
  }
  void Polygon(Drawing* d, const std::vector<Point3>& corners, Rgb fill, int box) const {
    Shape s;
    s.kind = Shape::Kind::kPolygon;
    for (const Point3& p : corners) s.points.push_back(At(p));
    s.colour = fill;
    s.box = box;
    d->shapes.push_back(std::move(s));
  }
  void Line(Drawing* d, const std::vector<Point3>& points, Rgb colour, double width, bool closed,
            int box) const {
    Shape s;
    s.kind = Shape::Kind::kPolyline;
    for (const Point3& p : points) s.points.push_back(At(p));
    s.colour = colour;
    s.line_width = width;
    s.closed = closed;
    s.box = box;
    d->shapes.push_back(std::move(s));
  }

 private:
  double scale_;
  Pixel offset_;
};

void AddText(Drawing* d, double x, double y, double font_px, Rgb colour, std::string text) {
  Shape s;
  s.kind = Shape::Kind::kText;
  s.points = {{x, y}};
  s.font_px = font_px;
  s.colour = colour;
  s.text = std::move(text);
  d->shapes.push_back(std::move(s));
}

// The silhouette of a box (its six corners other than the nearest and the farthest), in order.
std::vector<Point3> Silhouette(const Point3& lo, const Point3& hi) {
  return {{hi[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]}, {lo[0], hi[1], lo[2]},
          {lo[0], hi[1], hi[2]}, {lo[0], lo[1], hi[2]}, {hi[0], lo[1], hi[2]}};
}

// The three visible faces of a piece (top, right, front), filled, then the edges that belong
// to its box's own outline (a piece cut from a cycle keeps the cuts unlined).
void DrawPiece(Drawing* d, const Painter& painter, const Cuboid& piece, const Cuboid& whole,
               Rgb base, double line_width, int box) {
  const Point3& lo = piece.lo;
  const Point3& hi = piece.hi;
  struct Face {
    int axis;
    double shade;
  };
  const Face faces[] = {{2, kTopShade}, {0, kRightShade}, {1, kFrontShade}};
  const Rgb edge = Shade(base, kEdgeShade);
  for (const Face& f : faces) {
    const int a = f.axis, b = (a + 1) % 3, c = (a + 2) % 3;
    // Corners of the face hi[a], going round in (b, c).
    auto corner = [&](double vb, double vc) {
      Point3 p{};
      p[a] = hi[a];
      p[b] = vb;
      p[c] = vc;
      return p;
    };
    const std::vector<Point3> ring = {corner(lo[b], lo[c]), corner(hi[b], lo[c]),
                                      corner(hi[b], hi[c]), corner(lo[b], hi[c])};
    painter.Polygon(d, ring, Shade(base, f.shade), box);
    if (hi[a] != whole.hi[a]) continue;  // a cut inside the box: the next piece covers it
    // Edge k runs from ring[k] to ring[k+1]: along b at c = lo, along c at b = hi, ...
    const bool real[4] = {lo[c] == whole.lo[c], hi[b] == whole.hi[b], hi[c] == whole.hi[c],
                          lo[b] == whole.lo[b]};
    if (real[0] && real[1] && real[2] && real[3]) {
      painter.Line(d, ring, edge, line_width, true, box);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      if (real[k]) painter.Line(d, {ring[k], ring[(k + 1) % 4]}, edge, line_width, false, box);
    }
  }
}

// The boxes seen at some point of a sample grid over the picture (spacing half a pixel, coarser
// for pictures over 1024 px, at most 2048 samples a side): along each sample's view ray the
// nearest box is the one whose stretch of the ray ends last. The rest cannot show (but for
// slivers narrower than the spacing) and are not drawn.
std::vector<bool> SeenBoxes(const std::vector<Cuboid>& boxes, const Painter& painter, int width,
                            int height) {
  const double spacing = std::max(0.5, std::max(width, height) / 2048.0);
  const int cols = static_cast<int>(width / spacing) + 1,
            rows = static_cast<int>(height / spacing) + 1;
  std::vector<float> nearest(std::size_t(cols) * rows, -INFINITY);
  std::vector<int> owner(nearest.size(), -1);
  for (int b = 0; b < static_cast<int>(boxes.size()); ++b) {
    const Cuboid& c = boxes[b];
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int corner = 0; corner < 8; ++corner) {
      const Pixel p = painter.At({corner & 1 ? c.hi[0] : c.lo[0], corner & 2 ? c.hi[1] : c.lo[1],
                                  corner & 4 ? c.hi[2] : c.lo[2]});
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
    const int i0 = std::max(0, static_cast<int>(std::ceil(x0 / spacing)));
    const int i1 = std::min(cols - 1, static_cast<int>(std::floor(x1 / spacing)));
    const int j0 = std::max(0, static_cast<int>(std::ceil(y0 / spacing)));
    const int j1 = std::min(rows - 1, static_cast<int>(std::floor(y1 / spacing)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Point3 o = painter.OnFloor({i * spacing, j * spacing});
        // The ray o + s (1, 1, 1) inside the box: s in (enter, leave).
        double enter = -INFINITY, leave = INFINITY;
        for (int a = 0; a < 3; ++a) {
          enter = std::max(enter, c.lo[a] - o[a]);
          leave = std::min(leave, c.hi[a] - o[a]);
        }
        const std::size_t at = std::size_t(j) * cols + i;
        if (enter < leave && leave > nearest[at])
          nearest[at] = static_cast<float>(leave), owner[at] = b;
      }
    }
  }
  std::vector<bool> seen(boxes.size(), false);
  for (int b : owner) {
    if (b >= 0) seen[b] = true;
  }
  return seen;
}

}  // namespace

std::uint32_t SkuColour(const std::string& sku) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : sku) h = (h ^ c) * 16777619u;
  // Hue from the low bits; saturation and value from others, so that near hues still differ.
  const double hue = (h % 360u) / 60.0;
  const double sat = 0.40 + 0.10 * ((h >> 9) % 4);
  const double val = 0.82 + 0.06 * ((h >> 11) % 3);
  const double chroma = val * sat;
  const double x = chroma * (1 - std::fabs(std::fmod(hue, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = chroma, g = x; break;
    case 1: r = x, g = chroma; break;
    case 2: g = chroma, b = x; break;
    case 3: g = x, b = chroma; break;
    case 4: r = x, b = chroma; break;
    default: r = chroma, b = x; break;
  }
  const double m = val - chroma;
  auto byte = [m](double v) { return std::uint32_t(std::lround((v + m) * 255)); };
  return byte(r) << 16 | byte(g) << 8 | byte(b);
}

Result<std::string> RenderPicture(const Scene& scene, const PictureOptions& options,
                                  Format format) {
  if (options.width < kMinWidth || options.width > kMaxWidth) {
    return Status::InvalidArgument("width must be from " + std::to_string(kMinWidth) + " to " +
                                   std::to_string(kMaxWidth) + " px");
  }
  const std::int64_t total = static_cast<std::int64_t>(scene.boxes.size());
  if (options.step > total) {
    return Status::InvalidArgument("step must be from 0 to " + std::to_string(total) +
                                   " (the bin's placements)");
  }
  const std::int64_t drawn = options.step < 0 ? total : options.step;
  if (drawn > kMaxPictureBoxes) {
    return Status::InvalidArgument("a picture draws at most " + std::to_string(kMaxPictureBoxes) +
                                   " placements; this one would draw " + std::to_string(drawn));
  }
  // The first `drawn` placements in sequence order.
  std::vector<int> order(scene.boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return scene.boxes[a].sequence < scene.boxes[b].sequence; });
  order.resize(drawn);

  Drawing d;
  d.width = options.width;
  std::vector<Cuboid> cuboids;
  for (int i : order) {
    const SceneBox& b = scene.boxes[i];
    cuboids.push_back(
        {b.position,
         {b.position[0] + b.size[0], b.position[1] + b.size[1], b.position[2] + b.size[2]}});
    d.boxes.push_back({b.sku, b.unit, b.sequence});
  }

  // The frame: the bin and every placement (drawn or not, so that the steps of a bin line up).
  Point3 lo{0, 0, 0}, hi = scene.bin_size;
  for (const SceneBox& b : scene.boxes) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.position[a]);
      hi[a] = std::max(hi[a], b.position[a] + b.size[a]);
    }
  }
  double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const Pixel p = Project(
        {corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1], corner & 4 ? hi[2] : lo[2]});
    u_min = std::min(u_min, p.x), u_max = std::max(u_max, p.x);
    v_min = std::min(v_min, p.y), v_max = std::max(v_max, p.y);
  }

  // Text: a title line on top, the legend (SKUs in order of first placement) below.
  const double margin = std::max(4.0, options.width / 40.0);
  const bool with_text = options.width >= kMinTextWidth;
  const double font_px = std::clamp(options.width / 45.0, 10.0, 22.0);
  const double line_px = 1.6 * font_px;
  std::vector<std::string> skus;
  for (const Drawing::BoxInfo& b : d.boxes) {
    if (std::find(skus.begin(), skus.end(), b.sku) == skus.end()) skus.push_back(b.sku);
  }
  struct LegendCell {
    double x;
    int row;
    std::string text;
    bool swatch;
  };
  std::vector<LegendCell> legend;
  int legend_rows = 0;
  if (with_text && !skus.empty()) {
    double x = margin;
    int row = 0;
    auto place = [&](std::string text, bool swatch) {
      const double w = (swatch ? 1.4 * font_px : 0) + TextWidth(text, font_px) + 1.4 * font_px;
      if (x > margin && x + w > options.width - margin) x = margin, ++row;
      legend.push_back({x, row, std::move(text), swatch});
      x += w;
    };
    const std::size_t shown = std::min<std::size_t>(skus.size(), kMaxLegendEntries);
    for (std::size_t i = 0; i < shown; ++i) place(Shortened(skus[i], kMaxLegendChars), true);
    if (skus.size() > shown) {
      place("+" + std::to_string(skus.size() - shown) + " more SKUs", false);
    }
    legend_rows = row + 1;
  }
  const double header = with_text ? line_px : 0;
  const double footer = legend_rows * line_px;
  const double room_w = options.width - 2 * margin;
  double scale = u_max > u_min ? room_w / (u_max - u_min) : 1;
  const double room_h = kMaxHeight - 2 * margin - header - footer;
  if (v_max > v_min && scale * (v_max - v_min) > room_h) scale = room_h / (v_max - v_min);
  const double view_h = scale * (v_max - v_min);
  d.height =
      std::clamp(static_cast<int>(std::ceil(2 * margin + header + view_h + footer)), 1, kMaxHeight);
  const Pixel offset{margin + (room_w - scale * (u_max - u_min)) / 2 - scale * u_min,
                     margin + header - scale * v_min};
  const Painter painter(scale, offset);
  const double line_width = options.width >= 1600 ? 1.5 : 1.0;

  d.title = scene.title.empty() ? std::string("bin") : scene.title;
  d.title += ": " + std::to_string(drawn) + " of " + std::to_string(total) + " placements";
  if (with_text) {
    const auto fits = static_cast<std::size_t>((options.width - 2 * margin) / (0.62 * font_px));
    AddText(&d, margin, margin + font_px, font_px, kText,
            Shortened(d.title, std::max<std::size_t>(fits, 4)));
  }

  // Behind everything: the floor and the bin's far edges; in front of everything: its near edges.
  const Point3& bin = scene.bin_size;
  const Point3 zero{0, 0, 0};
  painter.Polygon(&d, {{0, 0, 0}, {bin[0], 0, 0}, {bin[0], bin[1], 0}, {0, bin[1], 0}}, kFloor, -1);
  for (int a = 0; a < 3; ++a) {
    Point3 end = zero;
    end[a] = bin[a];
    painter.Line(&d, {zero, end}, kBinLine, 1, false, -1);
  }
  painter.Line(&d, Silhouette(zero, bin), kBinLine, 1, true, -1);

  // Large bins: only the boxes that can show are ordered and drawn.
  std::vector<int> shown(cuboids.size());
  std::iota(shown.begin(), shown.end(), 0);
  if (static_cast<std::int64_t>(cuboids.size()) > kCullAbove) {
    const std::vector<bool> seen = SeenBoxes(cuboids, painter, d.width, d.height);
    std::erase_if(shown, [&](int b) { return !seen[b]; });
  }
  std::vector<Cuboid> shown_cuboids;
  for (int b : shown) shown_cuboids.push_back(cuboids[b]);
  for (PaintPiece p : PaintOrder(shown_cuboids)) {
    p.box = shown[p.box];
    DrawPiece(&d, painter, p.piece, cuboids[p.box], FromHex(SkuColour(d.boxes[p.box].sku)),
              line_width, p.box);
  }

  painter.Line(&d, Silhouette(zero, bin), kBinLine, 1, true, -1);
  for (int a = 0; a < 3; ++a) {
    Point3 end = bin;
    end[a] = 0;
    painter.Line(&d, {bin, end}, kBinNearLine, 1, false, -1);
  }

  const double legend_top = margin + header + view_h;
  for (const LegendCell& cell : legend) {
    const double baseline = legend_top + (cell.row + 1) * line_px - 0.45 * font_px;
    double x = cell.x;
    if (cell.swatch) {
      const Rgb fill = FromHex(SkuColour(skus[&cell - legend.data()]));
      const double top = baseline - font_px * 0.85;
      Shape s;
      s.kind = Shape::Kind::kPolygon;
      s.points = {{x, top}, {x + font_px, top}, {x + font_px, top + font_px}, {x, top + font_px}};
      s.colour = fill;
      d.shapes.push_back(s);
      s.kind = Shape::Kind::kPolyline;
      s.closed = true;
      s.colour = Shade(fill, kEdgeShade);
      d.shapes.push_back(std::move(s));
      x += 1.4 * font_px;
    }
    AddText(&d, x, baseline, font_px, kText, cell.text);
  }

  if (format == Format::kSvg) return WriteSvg(d);
  std::string png, error;
  if (!WritePng(d, &png, &error)) return Status::Internal("PNG: " + error);
  return png;
}

}  // namespace jp::render
