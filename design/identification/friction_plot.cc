#include "design/identification/friction_plot.h"

#include <algorithm>

#include "observer/io/atomic_file.h"
#include "observer/io/csv.h"
#include "observer/io/input_error.h"
#include "observer/io/plot.h"

namespace wg2 {

void DrawFrictionPlot(const std::vector<FrictionPoint>& points, const std::vector<FrictionCurve>& curves,
                      const std::string& title, const std::string& png_path, OutputFiles* outputs) {
  auto fail = [&](const std::string& reason) {
    throw InputError(png_path, 0, outputs->OptionOf(png_path), reason);
  };
  if (points.empty()) fail("no friction points to plot");
  const PlotScratchDir scratch;
  const std::string& dir = scratch.path();

  double lo = 0.0, hi = 0.0;
  CsvWriter point_csv({"velocity", "friction", "sd"});
  for (const FrictionPoint& p : points) {
    point_csv.AddRow({p.velocity, p.friction, p.friction_sd});
    lo = std::min(lo, p.velocity);
    hi = std::max(hi, p.velocity);
  }
  const double margin = 0.05 * std::max(hi - lo, 1e-3);
  lo -= margin;
  hi += margin;
  std::vector<std::string> columns = {"velocity"};
  for (size_t c = 0; c < curves.size(); ++c) columns.push_back("c" + std::to_string(c + 1));
  CsvWriter curve_csv(columns);
  const int kSamples = 2001;  // dense enough to show a smooth form's tanh near zero
  std::vector<double> row(columns.size());
  for (int k = 0; k < kSamples; ++k) {
    const double v = lo + (hi - lo) * k / (kSamples - 1);
    row[0] = v;
    for (size_t c = 0; c < curves.size(); ++c) row[c + 1] = curves[c].law(v);
    curve_csv.AddRow(row);
  }
  const std::string points_path = dir + "/points.csv", curves_path = dir + "/curves.csv";
  WriteFileAtomically(points_path, point_csv.text());
  WriteFileAtomically(curves_path, curve_csv.text());

  std::string script;
  script += "set terminal pngcairo size 1100, 700 enhanced font \"Sans,10\" linewidth 1.2\n";
  script += "set output output_file\n";
  script += "set datafile separator comma\n";
  script += "set grid lc rgb \"#dddddd\"\n";
  // The key outside the data, in one row above the plot: the points near zero velocity are where
  // the forms differ.
  script += "set key outside top center horizontal box lc rgb \"#bbbbbb\"\n";
  script += "set title " + GnuplotString(title) + "\n";
  script += "set xlabel \"joint velocity (rad/s)\"\nset ylabel \"friction torque (N m)\"\n";
  script += "array color[5] = [\"#d62728\", \"#2ca02c\", \"#ff7f0e\", \"#9467bd\", \"#8c564b\"]\n";
  // The other curves dashed under the first (the fit), and the data over every curve.
  script += "plot ";
  for (size_t c = curves.size(); c-- > 0;) {
    script += GnuplotString(curves_path) + " using 1:" + std::to_string(c + 2) +
              " skip 1 with lines lw " + (c == 0 ? "1.8" : "1.4 dt 2") + " lc rgb color[" +
              std::to_string(c % 5 + 1) + "] title " + GnuplotString(curves[c].name) + ", \\\n     ";
  }
  script += GnuplotString(points_path) +
            " using 1:2:3 skip 1 with yerrorbars pt 7 ps 0.8 lc rgb \"#1f77b4\""
            " title \"friction points (plateau mean, error bar +-1 s.d. over the plateau)\"";
  script += "\n";
  RunGnuplotScript(script, scratch, png_path, outputs);
}

}  // namespace wg2
