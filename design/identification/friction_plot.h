// The friction plot of paper Figure 4: friction points (velocity, friction torque) from the
// constant-velocity segments as markers, with their standard deviation over the segment as error
// bars, and the laws as curves over the velocity range: the first (the fit) solid over the others
// (dashed), the points over every curve. Drawn by gnuplot (gnuplot-nox,
// pngcairo), like the commands' other plots (observer/io/plot.h); the PNG is staged in the command's
// outputs (observer/io/output_files.h) and replaces its target at their Commit.
#ifndef WG2_DESIGN_IDENTIFICATION_FRICTION_PLOT_H_
#define WG2_DESIGN_IDENTIFICATION_FRICTION_PLOT_H_

#include <functional>
#include <string>
#include <vector>

#include "design/identification/friction_points.h"
#include "observer/io/output_files.h"

namespace wg2 {

struct FrictionCurve {
  std::string name;                      // legend
  std::function<double(double)> law;     // tau_fri(dq) [N*m]
};

// `png_path` must be a declared output of `outputs`. Throws InputError (png_path, its option, reason)
// when there is nothing to draw, gnuplot is missing or fails, or the file cannot be written.
void DrawFrictionPlot(const std::vector<FrictionPoint>& points, const std::vector<FrictionCurve>& curves,
                      const std::string& title, const std::string& png_path, OutputFiles* outputs);

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_FRICTION_PLOT_H_
