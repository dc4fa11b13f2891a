#include "rdogm/cluster/oriented_box.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rdogm::cluster {

namespace {

constexpr double kPi = 3.14159265358979323846;

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace

double normalizeBoxYaw(double yaw_rad) {
  double y = std::fmod(yaw_rad, kPi);  // (−π, π)
  if (y <= -kPi / 2) y += kPi;
  if (y > kPi / 2) y -= kPi;
  return y;
}

std::vector<Point2> convexHull(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  const std::size_t n = pts.size();
  if (n <= 2) return pts;
  std::vector<Point2> hull(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // last point equals the first
  return hull;
}

OrientedBox minAreaRect(const std::vector<Point2>& points) {
  OrientedBox box;
  const std::vector<Point2> h = convexHull(points);
  if (h.empty()) return box;
  if (h.size() == 1) {
    box.cx_m = h[0].x;
    box.cy_m = h[0].y;
    return box;
  }
  if (h.size() == 2) {
    box.cx_m = 0.5 * (h[0].x + h[1].x);
    box.cy_m = 0.5 * (h[0].y + h[1].y);
    box.length_m = std::hypot(h[1].x - h[0].x, h[1].y - h[0].y);
    box.yaw_rad = normalizeBoxYaw(std::atan2(h[1].y - h[0].y, h[1].x - h[0].x));
    return box;
  }
  const std::size_t n = h.size();
  auto nxt = [n](std::size_t i) { return (i + 1) % n; };
  auto dot = [](double ux, double uy, const Point2& a, const Point2& o) {
    return ux * (a.x - o.x) + uy * (a.y - o.y);
  };
  std::size_t far = 0, right = 0, left = 0;
  double best_area = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = h[i];
    const Point2& b = h[nxt(i)];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const double nx = -uy, ny = ux;  // inward normal of a counter-clockwise hull
    if (i == 0) {
      for (std::size_t j = 0; j < n; ++j) {
        if (dot(nx, ny, h[j], a) > dot(nx, ny, h[far], a)) far = j;
        if (dot(ux, uy, h[j], a) > dot(ux, uy, h[right], a)) right = j;
        if (dot(ux, uy, h[j], a) < dot(ux, uy, h[left], a)) left = j;
      }
    } else {
      // The calipers turn counter-clockwise with the edge; each extreme point moves forward.
      for (std::size_t s = 0; s < n && dot(nx, ny, h[nxt(far)], a) > dot(nx, ny, h[far], a); ++s) {
        far = nxt(far);
      }
      for (std::size_t s = 0; s < n && dot(ux, uy, h[nxt(right)], a) > dot(ux, uy, h[right], a);
           ++s) {
        right = nxt(right);
      }
      for (std::size_t s = 0; s < n && dot(ux, uy, h[nxt(left)], a) < dot(ux, uy, h[left], a);
           ++s) {
        left = nxt(left);
      }
    }
    const double u_max = dot(ux, uy, h[right], a);
    const double u_min = dot(ux, uy, h[left], a);
    const double n_max = dot(nx, ny, h[far], a);
    const double area = (u_max - u_min) * n_max;
    if (best_area < 0.0 || area < best_area) {
      best_area = area;
      const double um = 0.5 * (u_max + u_min), nm = 0.5 * n_max;
      box.cx_m = a.x + ux * um + nx * nm;
      box.cy_m = a.y + uy * um + ny * nm;
      box.length_m = u_max - u_min;
      box.width_m = n_max;
      box.yaw_rad = std::atan2(uy, ux);
    }
  }
  if (box.width_m > box.length_m) {
    std::swap(box.width_m, box.length_m);
    box.yaw_rad += kPi / 2;
  }
  box.yaw_rad = normalizeBoxYaw(box.yaw_rad);
  return box;
}

}  // namespace rdogm::cluster
