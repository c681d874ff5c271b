// Ceres logs through glog. Its line search warns, now and then, of a degenerate interpolation
// ("Trying to extract roots from a constant polynomial"), which is harmless in the design's local
// searches (the Ceres refinements of design/branch_and_bound.h: the incumbent only, never a bound),
// and glog prefixes the first such line with "Logging before InitGoogleLogging()". A command's
// stderr is its progress and its reasons; these lines are neither. The commands that run the design
// call this once, first thing in main: glog to stderr only (no log files), errors and worse, unless
// the environment sets GLOG_minloglevel or GLOG_logtostderr (glog reads them; they are kept, for
// debugging). A program embedding the design keeps its own glog set-up: no library code calls this.
#ifndef WG2_DESIGN_CERES_LOGGING_H_
#define WG2_DESIGN_CERES_LOGGING_H_

namespace wg2 {

// `program_name` must outlive the process's logging (argv[0] does); later calls do nothing.
void QuietCeresLogging(const char* program_name);

}  // namespace wg2

#endif  // WG2_DESIGN_CERES_LOGGING_H_
