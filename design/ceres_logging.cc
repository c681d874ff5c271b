#include "design/ceres_logging.h"

#include <mutex>

#include <glog/logging.h>

namespace wg2 {

void QuietCeresLogging(const char* program_name) {
  static std::once_flag once;
  std::call_once(once, [program_name] {
    FLAGS_logtostderr = true;                // glog's default writes log files under /tmp
    FLAGS_minloglevel = google::GLOG_ERROR;  // warnings and info of Ceres' internals dropped
    google::InitGoogleLogging(program_name);
  });
}

}  // namespace wg2
