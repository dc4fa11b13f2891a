// Render a dynamic grid snapshot to an RGB image in the paper's colours (Fig. 1): each cell in the
// colour of its most probable state (dynamic yellow, static brown, free grey, unknown blue), shaded
// by that probability; velocity arrows of dynamic cells; object boxes with id and class; ground
// truth boxes in outline; a scale bar and the timestamp. Pure (libpng for the file only).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// 8-bit RGB, row-major, row 0 at the top (largest world y).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3

  void resize(int w, int h, Rgb fill = {});
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);  ///< ignores pixels outside
};

/// A ground-truth box to draw in outline (world frame).
struct GtBox {
  double x_m = 0.0, y_m = 0.0;
  double length_m = 0.0, width_m = 0.0;
  double yaw_rad = 0.0;
  ObjectClass cls = ObjectClass::kCar;
};

struct Palette {
  Rgb dynamic{255, 215, 0};   ///< yellow
  Rgb static_{139, 90, 43};   ///< brown
  Rgb free{170, 170, 170};    ///< grey
  Rgb unknown{30, 60, 150};   ///< blue
  Rgb velocity{220, 30, 30};  ///< arrows
  Rgb object{255, 40, 200};   ///< object boxes and labels
  Rgb gt{40, 230, 60};        ///< ground-truth outlines
  Rgb text{255, 255, 255};
  Rgb ego{255, 255, 255};
};

struct RenderOptions {
  int pixels_per_cell = 2;  ///< ≥ 1
  /// > 0: only the square of this half size around the ego is drawn; 0: the whole grid.
  double crop_half_size_m = 0.0;
  /// Shade: colour = base · (shade_floor + (1 − shade_floor) · p_max); 1 → flat colours.
  double shade_floor = 0.35;
  bool draw_velocity = true;
  int velocity_stride_cells = 3;  ///< one arrow per this many cells along each axis
  double velocity_arrow_s = 0.5;  ///< arrow length = speed · this (metres on the map)
  double velocity_min_mps = 0.3;  ///< no arrow for slower cells
  bool draw_objects = true;
  bool draw_gt = true;
  bool draw_labels = true;  ///< id and class beside each object box
  bool draw_scale_bar = true;
  double scale_bar_m = 10.0;
  bool draw_timestamp = true;
  int font_scale = 1;  ///< pixels per font dot
  Palette palette;
};

/// World ↔ image mapping of a rendered frame.
struct View {
  double min_x_m = 0.0, max_y_m = 0.0;  ///< world position of the image's top-left corner
  double pixels_per_m = 1.0;
  double px(double x_m) const { return (x_m - min_x_m) * pixels_per_m; }
  double py(double y_m) const { return (max_y_m - y_m) * pixels_per_m; }
};

/// The view renderFrame uses for `grid` and `options` (image size = its size).
View frameView(const GridSnapshot& grid, const RenderOptions& options, int& width_px,
               int& height_px);

/// Renders one frame into `out` (resized; buffers reused).
void renderFrame(const GridSnapshot& grid, const std::vector<ObjectState>& objects,
                 const std::vector<GtBox>& gt, const RenderOptions& options, Image& out);

/// Short class label drawn beside boxes: CAR, LRG, TW, PED, GRP.
const char* classShortName(ObjectClass c);

/// Writes an 8-bit RGB PNG (via a temporary file renamed into place). Throws std::runtime_error.
void writePng(const Image& image, const std::string& path);
/// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws std::runtime_error.
Image readPng(const std::string& path);

// ---- drawing primitives (also used by the recorder) ----
void drawLine(Image& img, double x0, double y0, double x1, double y1, Rgb c);
void drawArrow(Image& img, double x0, double y0, double x1, double y1, Rgb c);
/// Outline of an oriented rectangle, pixel coordinates (yaw counter-clockwise in world terms).
void drawBox(Image& img, const View& v, double cx_m, double cy_m, double length_m, double width_m,
             double yaw_rad, Rgb c);
/// Text in the built-in 5 × 7 font (digits, A–Z, a few symbols; lower case drawn as upper case);
/// (x, y) is the top-left corner. Returns the width drawn in pixels.
int drawText(Image& img, int x, int y, const std::string& text, Rgb c, int scale = 1);

}  // namespace rdogm::render
