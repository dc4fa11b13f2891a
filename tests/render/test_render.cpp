// renderFrame + writePng: the PNG decodes (libpng read back) and cells come out in the paper's
// colours (Fig. 1), shaded by their probability; boxes, arrows and crop.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

#include "rdogm/render/render.hpp"

namespace rdogm::render {
namespace {

// 20 x 10 cells at 0.5 m; cell (col, row) lower-left at (10 + col·0.5, -5 + row·0.5).
GridSnapshot makeGrid() {
  GridSnapshot g;
  g.timestamp_us = 12'345'678;
  g.width = 20;
  g.height = 10;
  g.resolution_m = 0.5;
  g.origin_x_m = 10.0;
  g.origin_y_m = -5.0;
  g.ego.x_m = 15.0;
  g.ego.y_m = -2.5;
  const std::size_t n = 200;
  g.p_unknown.assign(n, 1.0f);
  g.p_free.assign(n, 0.0f);
  g.p_static.assign(n, 0.0f);
  g.p_dynamic.assign(n, 0.0f);
  auto set = [&](int col, int row, float u, float f, float s, float d) {
    const int i = row * g.width + col;
    g.p_unknown[i] = u;
    g.p_free[i] = f;
    g.p_static[i] = s;
    g.p_dynamic[i] = d;
  };
  set(15, 8, 0.0f, 0.0f, 0.0f, 1.0f);  // dynamic
  set(2, 8, 0.0f, 0.0f, 1.0f, 0.0f);   // static
  set(2, 1, 0.0f, 1.0f, 0.0f, 0.0f);   // free
  set(17, 1, 0.1f, 0.1f, 0.1f, 0.7f);  // dynamic, less sure
  return g;
}

// Centre pixel of cell (col, row) for pixels_per_cell p (row 0 of the image = top).
Rgb cellPixel(const Image& img, const GridSnapshot& g, int col, int row, int p) {
  return img.at(col * p + p / 2, (g.height - 1 - row) * p + p / 2);
}

RenderOptions plain() {
  RenderOptions o;
  o.pixels_per_cell = 4;
  o.shade_floor = 0.35;
  o.draw_scale_bar = false;
  o.draw_timestamp = false;
  return o;
}

TEST(Render, PngDecodesAndCellsHaveThePaperColours) {
  const GridSnapshot g = makeGrid();
  const RenderOptions o = plain();
  Image img;
  renderFrame(g, {}, {}, o, img);
  ASSERT_EQ(img.width, 80);
  ASSERT_EQ(img.height, 40);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("rdogm_render_" + std::to_string(::getpid()) + ".png"))
                               .string();
  writePng(img, path);
  const Image back = readPng(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);

  const Palette pal;
  // Probability 1: the palette colour exactly.
  EXPECT_EQ(cellPixel(back, g, 15, 8, 4), pal.dynamic);  // yellow
  EXPECT_EQ(cellPixel(back, g, 2, 8, 4), pal.static_);   // brown
  EXPECT_EQ(cellPixel(back, g, 2, 1, 4), pal.free);      // grey
  EXPECT_EQ(cellPixel(back, g, 8, 5, 4), pal.unknown);   // blue
  // Yellow: strong red and green, little blue; brown: red > green > blue; grey: equal channels.
  const Rgb y = cellPixel(back, g, 15, 8, 4), b = cellPixel(back, g, 2, 8, 4);
  EXPECT_GT(y.r, 200);
  EXPECT_GT(y.g, 180);
  EXPECT_LT(y.b, 60);
  EXPECT_GT(b.r, b.g);
  EXPECT_GT(b.g, b.b);
  // P(dyn) = 0.7: same hue, darker by 0.35 + 0.65 * 0.7.
  const Rgb d7 = cellPixel(back, g, 17, 1, 4);
  const double s = 0.35 + 0.65 * 0.7;
  EXPECT_NEAR(d7.r, pal.dynamic.r * s, 1.0);
  EXPECT_NEAR(d7.g, pal.dynamic.g * s, 1.0);
  EXPECT_NEAR(d7.b, pal.dynamic.b * s, 1.0);
}

TEST(Render, ObjectBoxGroundTruthVelocityAndText) {
  GridSnapshot g = makeGrid();
  // A velocity arrow from dynamic cell (15, 8), pointing +x.
  g.vel_cells = {8u * 20u + 15u};
  g.mean_vx = {4.0f};
  g.mean_vy = {0.0f};
  g.var_vx = g.var_vy = g.cov_vxy = {0.0f};
  RenderOptions o = plain();
  o.velocity_stride_cells = 1;
  o.velocity_arrow_s = 0.5;  // 2 m = 16 px
  o.draw_labels = false;
  ObjectState obj;
  obj.x_m = 13.0;  // box 2 m x 1 m around (13, -3): columns 24..40 px, rows 12..20 px
  obj.y_m = -3.0;
  obj.length_m = 2.0;
  obj.width_m = 1.0;
  GtBox gt{18.0, -3.0, 2.0, 1.0, 0.0, ObjectClass::kCar};
  Image img;
  renderFrame(g, {obj}, {gt}, o, img);
  const View v = frameView(g, o, img.width, img.height);
  const Palette pal;
  // Object box edge (top edge at y = -2.5) in the object colour; GT box edge in the GT colour.
  EXPECT_EQ(img.at(static_cast<int>(v.px(13.0)), static_cast<int>(v.py(-2.5))), pal.object);
  EXPECT_EQ(img.at(static_cast<int>(v.px(18.0)), static_cast<int>(v.py(-2.5))), pal.gt);
  // Inside the GT box (outline only): the cell colour stays.
  EXPECT_EQ(img.at(static_cast<int>(v.px(18.2)), static_cast<int>(v.py(-3.2))), pal.unknown);
  // The arrow passes 1 m right of the cell centre (17.75 + 1, -0.75).
  EXPECT_EQ(img.at(static_cast<int>(v.px(18.75)), static_cast<int>(v.py(-0.75))), pal.velocity);
  // Text draws white pixels.
  Image t;
  t.resize(40, 10);
  EXPECT_EQ(drawText(t, 0, 0, "T=1.5S", Rgb{255, 255, 255}), 36);
  int lit = 0;
  for (int yy = 0; yy < t.height; ++yy)
    for (int xx = 0; xx < t.width; ++xx) lit += t.at(xx, yy) == Rgb{255, 255, 255};
  EXPECT_GT(lit, 20);
}

TEST(Render, CropAroundTheEgo) {
  const GridSnapshot g = makeGrid();
  RenderOptions o = plain();
  o.crop_half_size_m = 2.0;  // 4 cells each side of the ego cell (10, 5)
  Image img;
  renderFrame(g, {}, {}, o, img);
  EXPECT_EQ(img.width, 8 * 4);
  EXPECT_EQ(img.height, 8 * 4);
  const View v = frameView(g, o, img.width, img.height);
  EXPECT_DOUBLE_EQ(v.min_x_m, 13.0);
  EXPECT_DOUBLE_EQ(v.max_y_m, -0.5);  // rows 1..8 of 10
}

TEST(Render, UnreadablePngThrows) {
  EXPECT_THROW(readPng("/nonexistent/x.png"), std::runtime_error);
  Image empty;
  EXPECT_THROW(writePng(empty, "/tmp/never.png"), std::runtime_error);
}

}  // namespace
}  // namespace rdogm::render
