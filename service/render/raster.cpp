// The PNG writer of a Drawing: OpenCV's anti-aliased fills, lines and Hershey text on a BGR
// image, then cv::imencode. The only file of the renderer that includes OpenCV.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "service/render/drawing.h"

namespace jp::render {
namespace {

constexpr int kShift = 4;  // sub-pixel bits of the coordinates handed to OpenCV
constexpr double kOne = 1 << kShift;

cv::Scalar Bgr(Rgb c) { return {double(c.b), double(c.g), double(c.r)}; }

std::vector<cv::Point> Fixed(const std::vector<Pixel>& points) {
  std::vector<cv::Point> out;
  out.reserve(points.size());
  for (const Pixel& p : points) {
    out.emplace_back(static_cast<int>(std::lround(p.x * kOne)),
                     static_cast<int>(std::lround(p.y * kOne)));
  }
  return out;
}

// Hershey fonts are ASCII: every other character (a UTF-8 sequence) becomes one '?'.
std::string Ascii(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c < 0x80) {
      out += c >= 0x20 && c != 0x7F ? static_cast<char>(c) : '?';
    } else if ((c & 0xC0) != 0x80) {
      out += '?';
    }
  }
  return out;
}

}  // namespace

bool WritePng(const Drawing& d, std::string* png, std::string* error) {
  try {
    cv::Mat image(d.height, d.width, CV_8UC3, Bgr(d.background));
    for (const Shape& s : d.shapes) {
      switch (s.kind) {
        case Shape::Kind::kPolygon:
          cv::fillConvexPoly(image, Fixed(s.points), Bgr(s.colour), cv::LINE_AA, kShift);
          break;
        case Shape::Kind::kPolyline: {
          const std::vector<std::vector<cv::Point>> lines = {Fixed(s.points)};
          cv::polylines(image, lines, s.closed, Bgr(s.colour),
                        std::max(1, static_cast<int>(std::lround(s.line_width))), cv::LINE_AA,
                        kShift);
          break;
        }
        case Shape::Kind::kText: {
          // Hershey Simplex at scale 1 is about 22 px from baseline to cap: an em of ~31 px.
          const double scale = s.font_px / 31.0;
          cv::putText(image, Ascii(s.text),
                      cv::Point(static_cast<int>(std::lround(s.points[0].x)),
                                static_cast<int>(std::lround(s.points[0].y))),
                      cv::FONT_HERSHEY_SIMPLEX, scale, Bgr(s.colour), 1, cv::LINE_AA);
          break;
        }
      }
    }
    std::vector<uchar> bytes;
    if (!cv::imencode(".png", image, bytes)) {
      *error = "cv::imencode failed";
      return false;
    }
    png->assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    return true;
  } catch (const cv::Exception& e) {
    *error = e.what();
    return false;
  }
}

}  // namespace jp::render
