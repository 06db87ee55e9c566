#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <memory>

#include "hybridnav/bench/canvas.hpp"
#include "hybridnav/world/scene.hpp"

using namespace hybridnav;

namespace {

/// Decoded PNG pixels (R, G, B) of a picture.
class Png {
 public:
  explicit Png(const std::filesystem::path& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  std::array<int, 3> at(int x, int y) const {  // ARGB32 little-endian: B, G, R, A
    const unsigned char* p = cairo_image_surface_get_data(surface_) +
                             y * cairo_image_surface_get_stride(surface_) + 4 * x;
    return {p[2], p[1], p[0]};
  }

 private:
  cairo_surface_t* surface_;
};

world::Scene emptyScene(double width_m, double height_m) {
  world::Scene scene;
  scene.name = "keys";
  scene.grid = std::make_shared<world::OccupancyGrid>(static_cast<int>(width_m / 0.05),
                                                      static_cast<int>(height_m / 0.05), 0.05);
  return scene;
}

}  // namespace

TEST(CanvasKeys, ScaleBarLengthIsTheLargestRoundLengthThatFits) {
  EXPECT_DOUBLE_EQ(bench::SceneCanvas::scaleBarLength(4.0), 2.0);
  EXPECT_DOUBLE_EQ(bench::SceneCanvas::scaleBarLength(12.0), 10.0);
  EXPECT_DOUBLE_EQ(bench::SceneCanvas::scaleBarLength(0.7), 0.5);
  EXPECT_DOUBLE_EQ(bench::SceneCanvas::scaleBarLength(5.0), 5.0);
  EXPECT_DOUBLE_EQ(bench::SceneCanvas::scaleBarLength(0.0), 0.0);
}

TEST(CanvasKeys, ScaleBarColourBarAndLegendLandWhereTheySay) {
  // 10 m x 5 m at 40 px/m: 400 x 200 px. A fifth of the width is 2 m, so the bar is 2 m =
  // 80 px long, ending 14 px from the right edge, 12 px above the bottom, 4 px thick.
  bench::SceneCanvas canvas(emptyScene(10.0, 5.0), 40.0);
  canvas.drawMap();
  EXPECT_DOUBLE_EQ(canvas.drawScaleBar(), 2.0);
  canvas.drawSpeedColourBar(0.5);
  const bench::LegendEntry entries[] = {{"path", {0.0, 0.0, 1.0}, bench::LegendEntry::Mark::Patch}};
  canvas.drawLegend(entries);
  const auto path = std::filesystem::temp_directory_path() / "hybridnav_canvas_keys.png";
  canvas.writePng(path);
  Png png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 400);
  EXPECT_EQ(png.height(), 200);
  const std::array<int, 3> black{0, 0, 0};
  EXPECT_EQ(png.at(386 - 40, 200 - 14), black);  // middle of the bar
  EXPECT_EQ(png.at(386 - 78, 200 - 14), black);  // near its left end
  EXPECT_NE(png.at(386 - 84, 200 - 14), black);  // beyond it: the key's white box
  // The colour bar: 120 px (0.3 x width) ending 14 px from the right, 46-56 px from the
  // top; its middle is speedColour(0.5), pure green.
  const std::array<int, 3> mid = png.at(386 - 60, 51);
  EXPECT_GT(mid[1], 230);
  EXPECT_LT(mid[0], 25);
  EXPECT_LT(mid[2], 25);
  EXPECT_GT(png.at(386 - 118, 51)[2], 200);  // blue at 0 m/s
  EXPECT_GT(png.at(386 - 2, 51)[0], 200);    // red at v_max
  // The legend's blue patch: box from (10, 200 - 10 - 24), patch centred 18 px in, row 1.
  const std::array<int, 3> patch = png.at(28, 200 - 10 - 24 + 4 + 8);
  EXPECT_GT(patch[2], 200);
  EXPECT_LT(patch[0], 60);
  std::filesystem::remove(path);
}
