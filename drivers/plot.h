// Plots through gnuplot (Debian's gnuplot-nox, pngcairo terminal), drawn by the repository's script
// drivers/plot/panels.gp, which is built into the binaries (so an installed command needs no source
// tree). The PNG is written atomically: gnuplot draws into a temporary file next to it, which then
// replaces the target.
#ifndef WG2_DRIVERS_PLOT_H_
#define WG2_DRIVERS_PLOT_H_

#include <string>
#include <vector>

namespace wg2 {

struct PlotSeries {
  std::string name;       // legend
  std::vector<double> y;  // one value per time
};

struct PlotPanel {
  std::string title;
  std::string ylabel;
  std::vector<PlotSeries> series;  // the first one is drawn first, the others over it
};

struct PlotSpec {
  std::string title;
  std::string xlabel = "time (s)";
  int rows = 1, cols = 1;          // layout, rows * cols >= panels.size()
  std::vector<double> t;           // [s]
  std::vector<PlotPanel> panels;
};

// Draws `spec` into `png_path`. Throws InputError (png_path, reason) when the spec is inconsistent,
// gnuplot is missing or fails, or the file cannot be written.
void DrawPlot(const PlotSpec& spec, const std::string& png_path);

}  // namespace wg2

#endif  // WG2_DRIVERS_PLOT_H_
