#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/core/error.hpp"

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
  EXPECT_THROW(bench::writeChart(path, {}), core::InputError);
}

namespace {

std::filesystem::path writeText(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(TrainingCurve, PanelsHoldTheLogsColumnsAgainstStep) {
  const auto path = writeText("hybridnav_curve.csv",
                              "step,episode_return,success_rate,critic_loss,eval_return\n"
                              "100,-5,0.1,2.5,\n200,-2,0.4,1.5,-1\n300,1,0.8,1.0,\n");
  const bench::NumericCsv log = bench::readNumericCsv(path);
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_TRUE(std::isnan(log.rows[0][4]));
  const std::vector<bench::Panel> panels = bench::trainingCurvePanels(log, "run");
  ASSERT_EQ(panels.size(), 3u);  // return, outcomes, losses
  EXPECT_EQ(panels[0].title, "run: return");
  ASSERT_EQ(panels[0].series.size(), 2u);
  EXPECT_EQ(panels[0].series[0].y, (std::vector<double>{-5, -2, 1}));
  EXPECT_EQ(panels[0].series[1].x, (std::vector<double>{200}));  // empty cells left out
  EXPECT_EQ(panels[1].series.front().label, "success_rate");
  EXPECT_EQ(panels[2].series.front().label, "critic_loss");
  // Drawn: three 480 x 360 panels, with ink in each.
  const auto png_path = std::filesystem::temp_directory_path() / "hybridnav_curve.png";
  bench::writeChart(png_path, panels);
  cairo_surface_t* png = cairo_image_surface_create_from_png(png_path.c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 3 * 480);
  EXPECT_EQ(cairo_image_surface_get_height(png), 360);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  for (int panel = 0; panel < 3; ++panel) {
    int coloured = 0;  // pixels that are neither white nor grey: the series
    for (int y = 0; y < 360; ++y)
      for (int x = panel * 480; x < (panel + 1) * 480; ++x) {
        const unsigned char* p = data + y * stride + 4 * x;
        coloured += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60;
      }
    EXPECT_GT(coloured, 100) << "panel " << panel;
  }
  cairo_surface_destroy(png);
  std::filesystem::remove(png_path);
  std::filesystem::remove(path);
}

TEST(TrainingCurve, BadLogsAreNamedByFileLineAndColumn) {
  const auto ragged = writeText("hybridnav_ragged.csv", "step,episode_return\n1,2\n3\n");
  EXPECT_THROW(
      {
        try {
          bench::readNumericCsv(ragged);
        } catch (const core::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("hybridnav_ragged.csv:3"), std::string::npos);
          throw;
        }
      },
      core::InputError);
  const auto word = writeText("hybridnav_word.csv", "step,episode_return\n1,many\n");
  EXPECT_THROW(bench::readNumericCsv(word), core::InputError);
  const auto no_step = writeText("hybridnav_nostep.csv", "t,episode_return\n1,2\n");
  EXPECT_THROW(bench::trainingCurvePanels(bench::readNumericCsv(no_step), "x"), core::InputError);
  for (const auto& p : {ragged, word, no_step}) std::filesystem::remove(p);
}

TEST(NavigationSummary, BarsStandAsHighAsTheRates) {
  // One method at success 1.0, collision 0.5, timeout 0: y range [0, 1.25] over the plot
  // area 34 .. 312 px (360 - 48), so 1.0 is at 312 - 278 / 1.25 = 89.6 px and 0.5 at 200.8.
  const bench::Panel panel = bench::navigationSummaryPanel({{"td3", 1.0, 0.5, 0.0}}, "summary");
  ASSERT_EQ(panel.series.size(), 3u);
  EXPECT_EQ(panel.categories, (std::vector<std::string>{"td3"}));
  const auto path = std::filesystem::temp_directory_path() / "hybridnav_bars.png";
  bench::writeChart(path, {panel});
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  const auto green = [&](int x, int y) {
    const unsigned char* p = data + y * stride + 4 * x;
    return p[1] > 120 && p[2] < 90 && p[0] < 90;
  };
  const auto red = [&](int x, int y) {
    const unsigned char* p = data + y * stride + 4 * x;
    return p[2] > 180 && p[1] < 90;
  };
  // x: one category over [-0.5, 0.5] across the plot area.
  // Find the bars' columns by scanning the row just above the base.
  int green_x = -1, red_x = -1;
  for (int x = 0; x < 480; ++x) {
    if (green_x < 0 && green(x, 300)) green_x = x;
    if (red_x < 0 && red(x, 300)) red_x = x;
  }
  ASSERT_GE(green_x, 0);
  ASSERT_GE(red_x, 0);
  EXPECT_LT(green_x, red_x);             // success left of collision
  EXPECT_TRUE(green(green_x + 3, 95));   // the success bar reaches above 0.98
  EXPECT_FALSE(green(green_x + 3, 84));  // and not beyond 1.02
  EXPECT_TRUE(red(red_x + 3, 206));
  EXPECT_FALSE(red(red_x + 3, 195));
  cairo_surface_destroy(png);
  std::filesystem::remove(path);
}
