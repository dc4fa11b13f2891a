#include "rdogm/render/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rdogm::render {
namespace {

Rgb shade(Rgb base, double p, double floor) {
  const double s = std::clamp(floor + (1.0 - floor) * p, 0.0, 1.0);
  return Rgb{static_cast<std::uint8_t>(std::lround(base.r * s)),
             static_cast<std::uint8_t>(std::lround(base.g * s)),
             static_cast<std::uint8_t>(std::lround(base.b * s))};
}

}  // namespace

const char* classShortName(ObjectClass c) {
  switch (c) {
    case ObjectClass::kCar:
      return "CAR";
    case ObjectClass::kLargeVehicle:
      return "LRG";
    case ObjectClass::kTwoWheeler:
      return "TW";
    case ObjectClass::kPedestrian:
      return "PED";
    case ObjectClass::kPedestrianGroup:
      return "GRP";
  }
  return "?";
}

View frameView(const GridSnapshot& grid, const RenderOptions& o, int& width_px, int& height_px) {
  const int ppc = std::max(1, o.pixels_per_cell);
  View v;
  v.pixels_per_m = ppc / grid.resolution_m;
  int c0 = 0, r0 = 0, c1 = grid.width, r1 = grid.height;  // [c0, c1) x [r0, r1)
  if (o.crop_half_size_m > 0.0) {
    const int half = static_cast<int>(std::ceil(o.crop_half_size_m / grid.resolution_m));
    const int ec =
        static_cast<int>(std::floor((grid.ego.x_m - grid.origin_x_m) / grid.resolution_m));
    const int er =
        static_cast<int>(std::floor((grid.ego.y_m - grid.origin_y_m) / grid.resolution_m));
    c0 = std::clamp(ec - half, 0, grid.width);
    c1 = std::clamp(ec + half, 0, grid.width);
    r0 = std::clamp(er - half, 0, grid.height);
    r1 = std::clamp(er + half, 0, grid.height);
  }
  v.min_x_m = grid.origin_x_m + c0 * grid.resolution_m;
  v.max_y_m = grid.origin_y_m + r1 * grid.resolution_m;
  width_px = (c1 - c0) * ppc;
  height_px = (r1 - r0) * ppc;
  return v;
}

void drawLine(Image& img, double x0, double y0, double x1, double y1, Rgb c) {
  const double len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int steps = std::max(1, static_cast<int>(std::ceil(len)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    img.set(static_cast<int>(std::floor(x0 + t * (x1 - x0))),
            static_cast<int>(std::floor(y0 + t * (y1 - y0))), c);
  }
}

void drawArrow(Image& img, double x0, double y0, double x1, double y1, Rgb c) {
  drawLine(img, x0, y0, x1, y1, c);
  const double dx = x1 - x0, dy = y1 - y0;
  const double len = std::hypot(dx, dy);
  if (len < 1.0) return;
  constexpr double kHeadShare = 0.3, kHeadAngle = 0.5;  // head: 30 % of the length, ±0.5 rad
  const double h = std::max(2.0, kHeadShare * len);
  const double a = std::atan2(dy, dx);
  for (const double s : {kHeadAngle, -kHeadAngle}) {
    drawLine(img, x1, y1, x1 - h * std::cos(a + s), y1 - h * std::sin(a + s), c);
  }
}

void drawBox(Image& img, const View& v, double cx_m, double cy_m, double length_m, double width_m,
             double yaw_rad, Rgb c) {
  const double ca = std::cos(yaw_rad), sa = std::sin(yaw_rad);
  const double hl = length_m / 2, hw = width_m / 2;
  const double corner[4][2] = {{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}};
  double px[4], py[4];
  for (int i = 0; i < 4; ++i) {
    const double wx = cx_m + ca * corner[i][0] - sa * corner[i][1];
    const double wy = cy_m + sa * corner[i][0] + ca * corner[i][1];
    px[i] = v.px(wx);
    py[i] = v.py(wy);
  }
  for (int i = 0; i < 4; ++i) drawLine(img, px[i], py[i], px[(i + 1) % 4], py[(i + 1) % 4], c);
}

void renderFrame(const GridSnapshot& grid, const std::vector<ObjectState>& objects,
                 const std::vector<GtBox>& gt, const RenderOptions& o, Image& out) {
  int w = 0, h = 0;
  const View v = frameView(grid, o, w, h);
  const int ppc = std::max(1, o.pixels_per_cell);
  out.resize(w, h, o.palette.unknown);
  const std::size_t n = static_cast<std::size_t>(grid.width) * grid.height;
  const bool dense = grid.p_unknown.size() == n && grid.p_free.size() == n &&
                     grid.p_static.size() == n && grid.p_dynamic.size() == n;
  const int c0 = static_cast<int>(std::lround((v.min_x_m - grid.origin_x_m) / grid.resolution_m));
  const int r1 = static_cast<int>(std::lround((v.max_y_m - grid.origin_y_m) / grid.resolution_m));
  // Cells: the most probable state (ties: unknown, free, static, dynamic order), shaded by it.
  if (dense) {
    for (int py = 0; py < h; py += ppc) {
      const int row = r1 - 1 - py / ppc;
      for (int px = 0; px < w; px += ppc) {
        const int col = c0 + px / ppc;
        const std::size_t i = static_cast<std::size_t>(row) * grid.width + col;
        const float pu = grid.p_unknown[i], pf = grid.p_free[i], ps = grid.p_static[i],
                    pd = grid.p_dynamic[i];
        Rgb base = o.palette.unknown;
        float best = pu;
        if (pf > best) {
          best = pf;
          base = o.palette.free;
        }
        if (ps > best) {
          best = ps;
          base = o.palette.static_;
        }
        if (pd > best) {
          best = pd;
          base = o.palette.dynamic;
        }
        const Rgb c = shade(base, best, o.shade_floor);
        for (int dy = 0; dy < ppc; ++dy) {
          for (int dx = 0; dx < ppc; ++dx) out.set(px + dx, py + dy, c);
        }
      }
    }
  }
  // Velocity arrows of dynamic cells (sparse velocity statistics), thinned on a lattice.
  if (o.draw_velocity && dense) {
    const int stride = std::max(1, o.velocity_stride_cells);
    const std::size_t m =
        std::min({grid.vel_cells.size(), grid.mean_vx.size(), grid.mean_vy.size()});
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t c = grid.vel_cells[k];
      if (c >= n) continue;
      const int col = static_cast<int>(c % grid.width), row = static_cast<int>(c / grid.width);
      if (col % stride != 0 || row % stride != 0) continue;
      const float pd = grid.p_dynamic[c];
      if (!(pd > grid.p_unknown[c] && pd > grid.p_free[c] && pd > grid.p_static[c])) continue;
      const double vx = grid.mean_vx[k], vy = grid.mean_vy[k];
      if (std::hypot(vx, vy) < o.velocity_min_mps) continue;
      const double x = grid.origin_x_m + (col + 0.5) * grid.resolution_m;
      const double y = grid.origin_y_m + (row + 0.5) * grid.resolution_m;
      drawArrow(out, v.px(x), v.py(y), v.px(x + vx * o.velocity_arrow_s),
                v.py(y + vy * o.velocity_arrow_s), o.palette.velocity);
    }
  }
  if (o.draw_gt) {
    for (const GtBox& b : gt) {
      drawBox(out, v, b.x_m, b.y_m, b.length_m, b.width_m, b.yaw_rad, o.palette.gt);
    }
  }
  if (o.draw_objects) {
    for (const ObjectState& ob : objects) {
      drawBox(out, v, ob.x_m, ob.y_m, std::max(ob.length_m, grid.resolution_m),
              std::max(ob.width_m, grid.resolution_m), ob.yaw_rad, o.palette.object);
      drawArrow(out, v.px(ob.x_m), v.py(ob.y_m), v.px(ob.x_m + ob.vx_mps * o.velocity_arrow_s),
                v.py(ob.y_m + ob.vy_mps * o.velocity_arrow_s), o.palette.object);
      if (o.draw_labels) {
        const std::string label = std::to_string(ob.id) + " " + classShortName(ob.cls);
        drawText(out, static_cast<int>(v.px(ob.x_m + ob.length_m / 2)) + 2,
                 static_cast<int>(v.py(ob.y_m + ob.width_m / 2)) - 8 * o.font_scale, label,
                 o.palette.object, o.font_scale);
      }
    }
  }
  // Ego marker: a small cross.
  {
    const double ex = v.px(grid.ego.x_m), ey = v.py(grid.ego.y_m);
    constexpr double kEgoHalfPx = 4.0;
    drawLine(out, ex - kEgoHalfPx, ey, ex + kEgoHalfPx, ey, o.palette.ego);
    drawLine(out, ex, ey - kEgoHalfPx, ex, ey + kEgoHalfPx, o.palette.ego);
  }
  constexpr int kMarginPx = 4, kTextH = 7;
  const int fs = std::max(1, o.font_scale);
  if (o.draw_scale_bar && o.scale_bar_m > 0.0) {
    const int len = static_cast<int>(std::lround(o.scale_bar_m * v.pixels_per_m));
    const int y = h - kMarginPx - 1;
    for (int t = 0; t < 2; ++t)
      drawLine(out, kMarginPx, y - t, kMarginPx + len, y - t, o.palette.text);
    drawLine(out, kMarginPx, y - 4, kMarginPx, y, o.palette.text);
    drawLine(out, kMarginPx + len, y - 4, kMarginPx + len, y, o.palette.text);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%gM", o.scale_bar_m);
    drawText(out, kMarginPx + len + kMarginPx, y - kTextH * fs, buf, o.palette.text, fs);
  }
  if (o.draw_timestamp) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "T=%.3fS", static_cast<double>(grid.timestamp_us) * 1e-6);
    drawText(out, kMarginPx, kMarginPx, buf, o.palette.text, fs);
  }
}

}  // namespace rdogm::render
