// Plots through gnuplot (observer/io/plot.h): a PNG appears, atomically, and bad specs are refused.
#include "observer/io/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "observer/io/input_error.h"

namespace wg2 {
namespace {

namespace fs = std::filesystem;

PlotSpec TwoPanels() {
  PlotSpec spec;
  spec.title = "test's \"plot\"";
  spec.rows = 2;
  for (int k = 0; k < 100; ++k) spec.t.push_back(0.01 * k);
  for (int p = 0; p < 2; ++p) {
    PlotPanel panel;
    panel.title = "Joint " + std::to_string(p + 1);
    panel.ylabel = "torque (N m)";
    for (int s = 0; s < 2; ++s) {
      PlotSeries series;
      series.name = s == 0 ? "estimate" : "it's the truth";
      for (double t : spec.t) series.y.push_back((s + 1) * t * (p + 1));
      panel.series.push_back(series);
    }
    spec.panels.push_back(panel);
  }
  return spec;
}

TEST(DrawPlot, WritesAPng) {
  const fs::path dir = fs::path(::testing::TempDir()) / "wg2-plot-test";
  fs::create_directories(dir);
  const std::string png = (dir / "plot.png").string();
  fs::remove(png);
  DrawPlot(TwoPanels(), png);
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(png), 10000u);
  // Nothing left behind but the PNG.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

// Every branch of panels.gp: lines only, points only, both, dashed, marked and coloured series,
// with NaN where a series has no value. A gnuplot error in any of them fails the draw.
TEST(DrawPlot, DrawsEveryStyleOfSeries) {
  PlotSpec spec = TwoPanels();
  spec.cols = 2;
  spec.same_y_per_row = true;
  spec.panels[0].series[1].style = PlotStyle::kPoints;
  spec.panels[0].series[1].color = "#222222";
  spec.panels[1].series[0].style = PlotStyle::kDashed;
  spec.panels[1].series[1].style = PlotStyle::kLinePoints;
  PlotPanel points_only = spec.panels[0];
  points_only.series.erase(points_only.series.begin());
  points_only.series[0].y[3] = std::nan("");
  spec.panels.push_back(points_only);
  spec.rows = 2;
  const fs::path dir = fs::path(::testing::TempDir()) / "wg2-plot-styles";
  fs::create_directories(dir);
  const std::string png = (dir / "styles.png").string();
  DrawPlot(spec, png);
  EXPECT_GT(fs::file_size(png), 10000u);
  fs::remove_all(dir);
}

TEST(DrawPlot, RefusesInconsistentSpecs) {
  PlotSpec spec = TwoPanels();
  spec.rows = 1;
  EXPECT_THROW(DrawPlot(spec, "never.png"), InputError);
  spec = TwoPanels();
  spec.panels[1].series[0].y.pop_back();
  EXPECT_THROW(DrawPlot(spec, "never.png"), InputError);
  EXPECT_FALSE(fs::exists("never.png"));
}

}  // namespace
}  // namespace wg2
