// 2-D geometry for object extents: convex hull and minimum-area oriented bounding box.
#pragma once

#include <vector>

namespace rdogm::cluster {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// A rectangle: centre, extents along its own axes, orientation of its length axis.
struct OrientedBox {
  double cx_m = 0.0;
  double cy_m = 0.0;
  double length_m = 0.0;  ///< ≥ width_m
  double width_m = 0.0;
  double yaw_rad = 0.0;  ///< direction of the length axis, in (−π/2, π/2]
};

/// Convex hull (Andrew's monotone chain): counter-clockwise, starting at the lowest-x (then
/// lowest-y) point, without duplicate or collinear points. 0, 1 or 2 points for degenerate input.
std::vector<Point2> convexHull(std::vector<Point2> points);

/// Minimum-area enclosing rectangle by rotating calipers over the convex hull (O(n log n)).
/// Degenerate input: no points → all zeros; one distinct point → that point, 0 × 0; collinear
/// points → the segment, width 0. Non-finite coordinates are the caller's problem.
OrientedBox minAreaRect(const std::vector<Point2>& points);

/// Brings a yaw into (−π/2, π/2] (a box is symmetric under a half turn).
double normalizeBoxYaw(double yaw_rad);

}  // namespace rdogm::cluster
