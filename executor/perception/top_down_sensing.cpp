// Top-down sensing of a simulated cell. The camera looks straight down on the bin; its depth
// image is kept as height above the bin floor (camera height - depth), one float per pixel, with
// the image's columns along the bin's x and its rows along y (same handedness, so angles in the
// image are angles in the bin frame). Only a region of interest around the expected pose is
// rendered and processed, as a real pipeline crops: the box is looked for near where it was sent.
#include "executor/perception/top_down_sensing.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace jp::exec {
namespace {

constexpr double kPi = std::numbers::pi;
// Carton edges are rounded: a depth camera sees the seam between two touching boxes as a dip.
// Each top face is drawn with a one-pixel rim this much lower, which is what lets the threshold
// separate touching neighbours of the same height (it erodes every blob evenly, so centres and
// yaws are unbiased).
constexpr double kSeamDepth = 0.02;  // m
constexpr int kShift = 8;            // fractional bits of the polygon vertices
constexpr double kSubPixel = 1 << kShift;

double Wrap(double a) { return std::remainder(a, 2 * kPi); }

struct Roi {
  int u0 = 0, v0 = 0, cols = 0, rows = 0;  // pixels of the whole image (origin at -margin)
};

// Pixel coordinates (OpenCV's: integer values at pixel centres) of a bin-frame point.
cv::Point2d ToPixel(const TopDownCamera& cam, const Roi& roi, double x, double y) {
  return {(x + cam.margin) / cam.pixel - 0.5 - roi.u0, (y + cam.margin) / cam.pixel - 0.5 - roi.v0};
}

std::vector<cv::Point> Corners(const TopDownCamera& cam, const Roi& roi, const SceneBox& box) {
  const double c = std::cos(box.pose.yaw), s = std::sin(box.pose.yaw);
  std::vector<cv::Point> pts;
  for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double px = u * box.size[0] / 2, py = v * box.size[1] / 2;
    const cv::Point2d p =
        ToPixel(cam, roi, box.pose.x + c * px - s * py, box.pose.y + s * px + c * py);
    pts.emplace_back(static_cast<int>(std::lround(p.x * kSubPixel)),
                     static_cast<int>(std::lround(p.y * kSubPixel)));
  }
  return pts;
}

// minAreaRect's angle rests on a few hull pixels; a line fitted (least squares) to each side's
// contour pixels, corners left out, is sub-pixel. Returns the rect with the refined angle.
cv::RotatedRect RefineAngle(cv::RotatedRect rect, const std::vector<cv::Point>& contour) {
  const double theta = rect.angle * kPi / 180;
  const double c = std::cos(theta), s = std::sin(theta);
  const double hw = rect.size.width / 2, hh = rect.size.height / 2;
  constexpr double kCorner = 3;  // px left out at each corner
  std::vector<cv::Point2f> sides[4];
  for (const cv::Point& p : contour) {
    const double x = p.x - rect.center.x, y = p.y - rect.center.y;
    const double u = c * x + s * y, v = -s * x + c * y;  // along width, along height
    const double du = hw - std::abs(u), dv = hh - std::abs(v);
    if (du < dv && std::abs(v) < hh - kCorner) {
      sides[u > 0 ? 0 : 1].emplace_back(p);
    } else if (dv < du && std::abs(u) < hw - kCorner) {
      sides[v > 0 ? 2 : 3].emplace_back(p);
    }
  }
  double sum = 0, weight = 0;
  for (int side = 0; side < 4; ++side) {
    if (sides[side].size() < 10) continue;
    cv::Vec4f line;
    cv::fitLine(sides[side], line, cv::DIST_L2, 0, 0.01, 0.01);
    // Sides 0, 1 run along the height axis (theta + 90 deg), 2, 3 along the width (theta).
    const double direction = std::atan2(line[1], line[0]) - (side < 2 ? kPi / 2 : 0);
    const double deviation = std::remainder(direction - theta, kPi / 2);
    sum += deviation * sides[side].size();
    weight += sides[side].size();
  }
  if (weight > 0) rect.angle = static_cast<float>((theta + sum / weight) * 180 / kPi);
  return rect;
}

// Of the four quarter-turns of minAreaRect's angle, the box's yaw. OpenCV >= 4.5.1 reports the
// angle in [0, 90) degrees with width and height swapped to match, older versions (-90, 0]; the
// candidates below cover both. The box's x extent decides between the two parities when its
// sides differ clearly; then the candidate nearest the expected yaw wins.
double ResolveYaw(const cv::RotatedRect& rect, const SceneBox& box, double expected_yaw,
                  double pixel) {
  const double theta = rect.angle * kPi / 180;
  const double w = rect.size.width * pixel, h = rect.size.height * pixel;
  const double dx = box.size[0], dy = box.size[1];
  const bool sides_differ = std::abs(dx - dy) > 4 * pixel + 0.05 * std::max(dx, dy);
  // Parity 0: the box's x axis along the rect's width.
  const int parity =
      (std::abs(w - dx) + std::abs(h - dy) <= std::abs(h - dx) + std::abs(w - dy)) ? 0 : 1;
  double best = expected_yaw, best_distance = 1e9;
  for (int k = 0; k < 4; ++k) {
    if (sides_differ && k % 2 != parity) continue;
    const double candidate = theta + k * kPi / 2;
    const double distance = std::abs(Wrap(candidate - expected_yaw));
    if (distance < best_distance) {
      best_distance = distance;
      best = expected_yaw + Wrap(candidate - expected_yaw);
    }
  }
  return best;
}

}  // namespace

Result<BoxPose> SenseBox(const Scene& truth, int index, const BoxPose& expected,
                         const TopDownCamera& camera, std::uint64_t noise_seed) {
  if (index < 0 || index >= static_cast<int>(truth.placed.size())) {
    return Status::InvalidArgument("SenseBox: no box " + std::to_string(index) + " in the scene");
  }
  if (!(camera.pixel > 0) || camera.depth_noise < 0 || camera.margin < 0) {
    return Status::InvalidArgument("SenseBox: camera pixel > 0, depth_noise and margin >= 0");
  }
  const SceneBox& sensed_box = truth.placed[index];
  const double dx = sensed_box.size[0], dy = sensed_box.size[1];

  // The region of interest: the expected footprint's hull grown by a search margin (the box may
  // land off by its threshold region and a few degrees more).
  const double search = std::max(0.05, 0.15 * std::max(dx, dy));
  const double cy = std::abs(std::cos(expected.yaw)), sy = std::abs(std::sin(expected.yaw));
  const double reach_x = (cy * dx + sy * dy) / 2 + search,
               reach_y = (sy * dx + cy * dy) / 2 + search;
  const double radius = std::hypot(reach_x, reach_y);  // for the boxes worth drawing
  const int image_cols =
      static_cast<int>(std::ceil((truth.bin_size[0] + 2 * camera.margin) / camera.pixel));
  const int image_rows =
      static_cast<int>(std::ceil((truth.bin_size[1] + 2 * camera.margin) / camera.pixel));
  const auto to_index = [&](double metres) {
    return static_cast<int>(std::floor((metres + camera.margin) / camera.pixel));
  };
  Roi roi;
  roi.u0 = std::clamp(to_index(expected.x - reach_x), 0, image_cols);
  roi.v0 = std::clamp(to_index(expected.y - reach_y), 0, image_rows);
  const int u1 = std::clamp(to_index(expected.x + reach_x) + 1, 0, image_cols);
  const int v1 = std::clamp(to_index(expected.y + reach_y) + 1, 0, image_rows);
  roi.cols = u1 - roi.u0;
  roi.rows = v1 - roi.v0;
  if (roi.cols <= 2 || roi.rows <= 2) return Status::NotFound("SenseBox: outside the image");

  // Render: the floor at 0, every box's top face at its height, lowest first so that a higher
  // top hides what is under it.
  cv::Mat height(roi.rows, roi.cols, CV_32F, cv::Scalar(0));
  std::vector<int> order(truth.placed.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return truth.placed[a].pose.z + truth.placed[a].size[2] <
           truth.placed[b].pose.z + truth.placed[b].size[2];
  });
  for (const int i : order) {
    const SceneBox& box = truth.placed[i];
    const double reach = std::hypot(box.size[0], box.size[1]) / 2 + radius;
    if (std::hypot(box.pose.x - expected.x, box.pose.y - expected.y) > reach) continue;
    const double top = box.pose.z + box.size[2];
    const std::vector<cv::Point> corners = Corners(camera, roi, box);
    cv::fillConvexPoly(height, corners, cv::Scalar(top), cv::LINE_8, kShift);
    const std::vector<std::vector<cv::Point>> rim{corners};
    cv::polylines(height, rim, true, cv::Scalar(top - kSeamDepth), 1, cv::LINE_8, kShift);
  }
  if (camera.depth_noise > 0) {
    cv::RNG rng(noise_seed);
    cv::Mat noise(height.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0, camera.depth_noise);
    height += noise;
  }

  // Segment the expected top height.
  const double expected_top = expected.z + sensed_box.size[2];
  const double band = std::min(kSeamDepth / 2, std::max(0.002, 5 * camera.depth_noise));
  cv::Mat mask;
  cv::inRange(height, cv::Scalar(expected_top - band), cv::Scalar(expected_top + band), mask);
  // An opening cuts the one-pixel bridges left where two rims meet at a corner (contours are
  // 8-connected) and the odd noise pixel; it erodes and regrows every side alike.
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);

  const double expected_area = dx * dy / (camera.pixel * camera.pixel);
  const cv::Point2d expected_px = ToPixel(camera, roi, expected.x, expected.y);
  int best = -1;
  double best_distance = 1e300;
  cv::Point2d best_centre;
  cv::Mat best_blob;
  for (int c = 0; c < static_cast<int>(contours.size()); ++c) {
    const double area = cv::contourArea(contours[c]);
    if (area < 0.5 * expected_area || area > 1.5 * expected_area) continue;
    // The centroid of the blob's pixels (sub-pixel, better than the rectangle's centre).
    cv::Mat blob(mask.size(), CV_8U, cv::Scalar(0));
    cv::drawContours(blob, contours, c, cv::Scalar(255), cv::FILLED);
    const cv::Moments m = cv::moments(blob, true);
    if (m.m00 <= 0) continue;
    const cv::Point2d centre(m.m10 / m.m00, m.m01 / m.m00);
    const double distance = std::hypot(centre.x - expected_px.x, centre.y - expected_px.y);
    if (distance < best_distance) {
      best = c;
      best_distance = distance;
      best_centre = centre;
      best_blob = blob;
    }
  }
  if (best < 0) return Status::NotFound("SenseBox: no blob of the box's size near its target");

  BoxPose sensed;
  sensed.x = (best_centre.x + 0.5 + roi.u0) * camera.pixel - camera.margin;
  sensed.y = (best_centre.y + 0.5 + roi.v0) * camera.pixel - camera.margin;
  sensed.yaw = ResolveYaw(RefineAngle(cv::minAreaRect(contours[best]), contours[best]), sensed_box,
                          expected.yaw, camera.pixel);
  // The blob's interior (the rim excluded by the threshold already) averaged: the top height.
  sensed.z = cv::mean(height, mask & best_blob)[0] - sensed_box.size[2];
  return sensed;
}

}  // namespace jp::exec
