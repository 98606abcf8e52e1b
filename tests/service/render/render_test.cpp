#include "service/render/render.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <map>
#include <regex>
#include <sstream>

namespace jp::render {
namespace {

// A 1200 x 800 pallet: two SKUs on the floor, a third on top of the first.
Scene ThreeBoxes() {
  Scene s;
  s.bin_size = {1200, 800, 1000};
  s.title = "PO-1, bin 0 (1 bin)";
  s.boxes = {{"A&<1>", 0, {0, 0, 0}, {600, 400, 300}, 0},
             {"B", 0, {600, 0, 0}, {600, 400, 300}, 1},
             {"C", 0, {0, 0, 300}, {600, 400, 200}, 2}};
  return s;
}

std::string Render(const Scene& s, PictureOptions o, Format f) {
  Result<std::string> out = RenderPicture(s, o, f);
  EXPECT_TRUE(out.ok()) << out.status().message();
  return out.ok() ? *out : std::string();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// Each box group's first polygon (its top face) as pixel points, by data-sequence.
std::map<int, std::vector<cv::Point2d>> TopFaces(const std::string& svg) {
  std::map<int, std::vector<cv::Point2d>> out;
  const std::regex group(
      R"re(<g class="box"[^>]*data-sequence="(-?\d+)">\n<polygon points="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), group); it != std::sregex_iterator();
       ++it) {
    std::vector<cv::Point2d> points;
    std::istringstream in((*it)[2].str());
    std::string pair;
    while (in >> pair) {
      const std::size_t comma = pair.find(',');
      points.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
    }
    out.emplace(std::stoi((*it)[1].str()), points);
  }
  return out;
}

TEST(RenderPicture, SvgHasOneGroupPerBoxTitleAndLegend) {
  const std::string svg = Render(ThreeBoxes(), {}, Format::kSvg);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\""), std::string::npos);
  EXPECT_EQ(Count(svg, "<g class=\"box\""), 3);
  EXPECT_EQ(Count(svg, "</g>"), 3);
  // Each box: three faces filled, then their outline.
  EXPECT_EQ(Count(svg, "fill=\"none\" stroke="), 3 * 3 + /*bin*/ 8 + /*legend*/ 3);
  EXPECT_NE(svg.find("PO-1, bin 0 (1 bin): 3 of 3 placements"), std::string::npos);
  // The sku is escaped in attributes and legend text.
  EXPECT_NE(svg.find("data-sku=\"A&amp;&lt;1&gt;\""), std::string::npos);
  EXPECT_NE(svg.find(">A&amp;&lt;1&gt;</text>"), std::string::npos);
  EXPECT_EQ(svg.find("A&<"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(RenderPicture, StepDrawsTheFirstPlacementsInSequenceOrder) {
  Scene s = ThreeBoxes();
  std::swap(s.boxes[0], s.boxes[2]);  // listed out of sequence order
  const std::string svg = Render(s, {kDefaultWidth, 2}, Format::kSvg);
  EXPECT_EQ(Count(svg, "<g class=\"box\""), 2);
  EXPECT_NE(svg.find("data-sequence=\"0\""), std::string::npos);
  EXPECT_NE(svg.find("data-sequence=\"1\""), std::string::npos);
  EXPECT_EQ(svg.find("data-sequence=\"2\""), std::string::npos);
  EXPECT_NE(svg.find(": 2 of 3 placements"), std::string::npos);
  EXPECT_EQ(Count(Render(s, {kDefaultWidth, 0}, Format::kSvg), "<g class=\"box\""), 0);
}

// The bottom box is drawn before the one resting on it (painter's order, not sequence order).
TEST(RenderPicture, SvgDrawsBackToFront) {
  Scene s = ThreeBoxes();
  s.boxes[2].sequence = -1;  // the top box first in sequence
  const std::string svg = Render(s, {}, Format::kSvg);
  EXPECT_LT(svg.find("data-sequence=\"0\""), svg.find("data-sequence=\"-1\""));
}

TEST(RenderPicture, PngHasTheWidthAskedAndEveryBoxInkedAtItsTopFace) {
  const Scene s = ThreeBoxes();
  for (int width : {kMinWidth, 300, kDefaultWidth, 1600}) {
    const std::string png = Render(s, {width, -1}, Format::kPng);
    ASSERT_EQ(png.substr(1, 3), "PNG");
    const cv::Mat image =
        cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.cols, width);
    // The SVG of the same picture says where each box's top face is.
    const auto faces = TopFaces(Render(s, {width, -1}, Format::kSvg));
    ASSERT_EQ(faces.size(), 3u);
    for (const auto& [sequence, face] : faces) {
      cv::Point2d centre(0, 0);
      for (const cv::Point2d& p : face) centre += p / double(face.size());
      const cv::Vec3b bgr = image.at<cv::Vec3b>(int(centre.y), int(centre.x));
      EXPECT_NE(bgr, cv::Vec3b(255, 255, 255)) << "width " << width << " sequence " << sequence;
      if (sequence == 0) continue;  // under C: its top face is hidden
      // Nothing is in front of B's and C's top faces: they have their SKU's colour.
      const std::uint32_t rgb = SkuColour(s.boxes[sequence].sku);
      EXPECT_NEAR(bgr[2], int(rgb >> 16 & 255), 2) << "width " << width;
      EXPECT_NEAR(bgr[1], int(rgb >> 8 & 255), 2);
      EXPECT_NEAR(bgr[0], int(rgb & 255), 2);
    }
  }
}

// Beyond kCullAbove placements only the boxes that can show are drawn: of an 11³ cube of unit
// boxes, the 331 with a face on the right, front or top.
TEST(RenderPicture, LargeBinsDrawOnlyTheBoxesThatShow) {
  Scene s;
  s.bin_size = {11, 11, 11};
  for (int x = 0; x < 11; ++x) {
    for (int y = 0; y < 11; ++y) {
      for (int z = 0; z < 11; ++z) {
        const bool surface = x == 10 || y == 10 || z == 10;
        s.boxes.push_back({surface ? "out" : "in",
                           0,
                           {double(x), double(y), double(z)},
                           {1, 1, 1},
                           static_cast<int>(s.boxes.size())});
      }
    }
  }
  ASSERT_GT(static_cast<std::int64_t>(s.boxes.size()), kCullAbove);
  const std::string svg = Render(s, {}, Format::kSvg);
  EXPECT_EQ(Count(svg, "<g class=\"box\""), 331);
  EXPECT_EQ(Count(svg, "<g class=\"box\" data-sku=\"in\""), 0);
  EXPECT_NE(svg.find(": 1331 of 1331 placements"), std::string::npos);
}

// A long order id cannot push the title line out of the picture: it ends in "...".
TEST(RenderPicture, LongTitleIsShortenedToTheWidth) {
  Scene s = ThreeBoxes();
  s.title = std::string(200, 'X');
  const std::string svg = Render(s, {300, -1}, Format::kSvg);
  const std::size_t text = svg.find("<text ");
  ASSERT_NE(text, std::string::npos);
  const std::string line = svg.substr(text, svg.find("</text>", text) - text);
  EXPECT_NE(line.find("..."), std::string::npos) << line;
  EXPECT_LT(line.size(), 120u) << line;
  EXPECT_NE(svg.find("<title>" + s.title + ": 3 of 3 placements</title>"), std::string::npos);
}

TEST(RenderPicture, TallBinIsScaledToTheHeightLimit) {
  Scene s;
  s.bin_size = {10, 10, 100000};
  const std::string png = Render(s, {kMaxWidth, -1}, Format::kPng);
  const cv::Mat image = cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, kMaxWidth);
  EXPECT_LE(image.rows, kMaxHeight);
}

TEST(RenderPicture, RefusesWidthAndStepOutOfRange) {
  const Scene s = ThreeBoxes();
  for (int width : {kMinWidth - 1, kMaxWidth + 1, 0}) {
    Result<std::string> out = RenderPicture(s, {width, -1}, Format::kPng);
    ASSERT_FALSE(out.ok());
    EXPECT_EQ(out.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(out.status().message().find("width"), std::string::npos);
  }
  Result<std::string> out = RenderPicture(s, {kDefaultWidth, 4}, Format::kSvg);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("from 0 to 3"), std::string::npos);
}

TEST(SkuColour, StableAndDistinct) {
  EXPECT_EQ(SkuColour("A"), SkuColour(std::string("A")));
  EXPECT_NE(SkuColour("A"), SkuColour("B"));
}

}  // namespace
}  // namespace jp::render
