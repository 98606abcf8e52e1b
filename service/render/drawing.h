// The picture as a list of 2-D primitives in drawing order, in pixels (y down): what render.cpp
// lays out and the two writers (SVG text here, PNG in raster.cpp) put out the same way.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace jp::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Pixel {
  double x = 0, y = 0;
};

struct Shape {
  enum class Kind { kPolygon, kPolyline, kText };
  Kind kind = Kind::kPolygon;
  std::vector<Pixel> points;  // polygon (convex, filled) or polyline; text: the baseline start
  Rgb colour;
  double line_width = 1;  // polylines
  bool closed = false;    // polylines
  double font_px = 0;     // text: the cap height is about 0.7 of it
  std::string text;       // UTF-8
  int box = -1;           // the scene box (sequence order index) drawn, -1: bin, title, legend
};

struct Drawing {
  int width = 0, height = 0;
  Rgb background{255, 255, 255};
  std::string title;
  std::vector<Shape> shapes;
  // Per drawn box (sequence order): its sku, unit and sequence, for the SVG's data attributes.
  struct BoxInfo {
    std::string sku;
    std::int64_t unit = 0;
    int sequence = 0;
  };
  std::vector<BoxInfo> boxes;
};

std::string WriteSvg(const Drawing& drawing);
// PNG bytes (OpenCV: anti-aliased fills and lines, cv::imencode); kInternal text on failure.
bool WritePng(const Drawing& drawing, std::string* png, std::string* error);

}  // namespace jp::render
