// The SVG writer of a Drawing: one <g class="box"> per box drawn (data-sku, data-unit,
// data-sequence), the bin, title and legend outside them.
#include <cstdio>

#include "service/render/drawing.h"

namespace jp::render {
namespace {

// XML character data and attribute values; control characters (not allowed in XML 1.0) dropped.
std::string Escaped(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7F) out += c;
    }
  }
  return out;
}

std::string Colour(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

std::string Points(const std::vector<Pixel>& points) {
  std::string out;
  char buf[48];
  for (const Pixel& p : points) {
    std::snprintf(buf, sizeof buf, "%s%.2f,%.2f", out.empty() ? "" : " ", p.x, p.y);
    out += buf;
  }
  return out;
}

}  // namespace

std::string WriteSvg(const Drawing& d) {
  std::string out;
  const std::string w = std::to_string(d.width), h = std::to_string(d.height);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"sans-serif\">\n";
  out += "<title>" + Escaped(d.title) + "</title>\n";
  out += "<rect width=\"" + w + "\" height=\"" + h + "\" fill=\"" + Colour(d.background) + "\"/>\n";
  int open_box = -1;
  for (const Shape& s : d.shapes) {
    if (s.box != open_box) {
      if (open_box >= 0) out += "</g>\n";
      open_box = s.box;
      if (open_box >= 0) {
        const Drawing::BoxInfo& b = d.boxes[open_box];
        out += "<g class=\"box\" data-sku=\"" + Escaped(b.sku) + "\" data-unit=\"" +
               std::to_string(b.unit) + "\" data-sequence=\"" + std::to_string(b.sequence) +
               "\">\n";
      }
    }
    switch (s.kind) {
      case Shape::Kind::kPolygon:
        out += "<polygon points=\"" + Points(s.points) + "\" fill=\"" + Colour(s.colour) + "\"/>\n";
        break;
      case Shape::Kind::kPolyline: {
        char width[32];
        std::snprintf(width, sizeof width, "%.2f", s.line_width);
        out += std::string(s.closed ? "<polygon" : "<polyline") + " points=\"" + Points(s.points) +
               "\" fill=\"none\" stroke=\"" + Colour(s.colour) + "\" stroke-width=\"" + width +
               "\" stroke-linejoin=\"round\"/>\n";
        break;
      }
      case Shape::Kind::kText: {
        char at[96];
        std::snprintf(at, sizeof at, "x=\"%.2f\" y=\"%.2f\" font-size=\"%.2f\"", s.points[0].x,
                      s.points[0].y, s.font_px);
        out += std::string("<text ") + at + " fill=\"" + Colour(s.colour) + "\">" +
               Escaped(s.text) + "</text>\n";
        break;
      }
    }
  }
  if (open_box >= 0) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace jp::render
