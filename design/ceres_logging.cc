#include "design/ceres_logging.h"

#include <cstdlib>
#include <mutex>

#include <glog/logging.h>

namespace wg2 {

void QuietCeresLogging(const char* program_name) {
  static std::once_flag once;
  std::call_once(once, [program_name] {
    // glog's defaults write log files under /tmp and print Ceres' internal warnings.
    if (std::getenv("GLOG_logtostderr") == nullptr) FLAGS_logtostderr = true;
    if (std::getenv("GLOG_minloglevel") == nullptr) FLAGS_minloglevel = google::GLOG_ERROR;
    google::InitGoogleLogging(program_name);
  });
}

}  // namespace wg2
