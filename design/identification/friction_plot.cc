#include "design/identification/friction_plot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "observer/io/atomic_file.h"
#include "observer/io/csv.h"
#include "observer/io/input_error.h"

extern char** environ;

namespace wg2 {
namespace {

// gnuplot string literal: double quotes, with backslashes and quotes escaped.
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

int RunGnuplot(const std::string& script) {
  const char* argv[] = {"gnuplot", script.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace

void DrawFrictionPlot(const std::vector<FrictionPoint>& points, const std::vector<FrictionCurve>& curves,
                      const std::string& title, const std::string& png_path) {
  auto fail = [&](const std::string& reason) { throw InputError(png_path, 0, "", reason); };
  if (points.empty()) fail("no friction points to plot");
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base != nullptr && *base ? base : "/tmp") + "/wg2-friction-plot.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (mkdtemp(name.data()) == nullptr) fail(std::string("cannot create a temporary directory: ") + std::strerror(errno));
  const std::string dir = name.data();
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } cleanup{dir};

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

  const std::string temp_png = png_path + ".tmp." + std::to_string(::getpid()) + ".png";
  std::string script;
  script += "set terminal pngcairo size 1100, 700 enhanced font \"Sans,10\" linewidth 1.2\n";
  script += "set output " + Quoted(temp_png) + "\n";
  script += "set datafile separator comma\n";
  script += "set grid lc rgb \"#dddddd\"\n";
  script += "set key top left opaque box lc rgb \"#bbbbbb\"\n";
  script += "set title " + Quoted(title) + "\n";
  script += "set xlabel \"joint velocity (rad/s)\"\nset ylabel \"friction torque (N m)\"\n";
  script += "array color[5] = [\"#d62728\", \"#2ca02c\", \"#ff7f0e\", \"#9467bd\", \"#8c564b\"]\n";
  script += "plot " + Quoted(points_path) +
            " using 1:2:3 skip 1 with yerrorbars pt 7 ps 0.8 lc rgb \"#1f77b4\" title \"friction points\"";
  for (size_t c = 0; c < curves.size(); ++c) {
    script += ", \\\n     " + Quoted(curves_path) + " using 1:" + std::to_string(c + 2) +
              " skip 1 with lines lw 1.6 lc rgb color[" + std::to_string(c % 5 + 1) + "] title " +
              Quoted(curves[c].name);
  }
  script += "\n";
  const std::string script_path = dir + "/plot.gp";
  WriteFileAtomically(script_path, script);
  const int status = RunGnuplot(script_path);
  if (status != 0) {
    std::remove(temp_png.c_str());
    fail(status < 0 ? "cannot run gnuplot (install Debian's gnuplot-nox)"
                    : "gnuplot failed with exit status " + std::to_string(status));
  }
  if (std::rename(temp_png.c_str(), png_path.c_str()) != 0) {
    const int error = errno;
    std::remove(temp_png.c_str());
    fail(std::string("cannot write: ") + std::strerror(error));
  }
}

}  // namespace wg2
