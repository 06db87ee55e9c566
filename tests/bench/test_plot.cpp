#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/world/error.hpp"

using namespace hybridnav;

TEST(Chart, DrawsTheSeriesWhereItsValuesAre) {
  const auto path = std::filesystem::temp_directory_path() / "hybridnav_chart.png";
  bench::Panel left;
  left.title = "left";
  left.x_range = {{0.0, 1.0}};
  left.y_range = {{0.0, 1.0}};
  bench::Series line{"half", {0.0, 1.0}, {0.5, 0.5}, {1.0, 0.0, 0.0}, false, false};
  left.series.push_back(line);
  bench::Panel right = left;
  right.series[0].colour = {0.0, 0.0, 1.0};
  bench::writeChart(path, {left, right}, 400, 300);
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 800);
  EXPECT_EQ(cairo_image_surface_get_height(png), 300);
  // y = 0.5 lies halfway between the plot area's top (34 px) and bottom (300 - 48 px).
  const int row = (34 + 252) / 2, stride = cairo_image_surface_get_stride(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const auto pixel = [&](int x, int y) {  // ARGB32 little-endian: B, G, R, A
    const unsigned char* p = data + y * stride + 4 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  EXPECT_GT(pixel(200, row)[0], 200);  // red in the left panel
  EXPECT_LT(pixel(200, row)[2], 60);
  EXPECT_GT(pixel(600, row)[2], 200);                                    // blue in the right one
  EXPECT_EQ(pixel(200, row - 40), (std::array<int, 3>{255, 255, 255}));  // background
  cairo_surface_destroy(png);
  std::filesystem::remove(path);
  EXPECT_THROW(bench::writeChart(path, {}), world::InputError);
}
