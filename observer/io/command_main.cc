#include "observer/io/command_main.h"

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>

#include "observer/io/input_error.h"

namespace wg2 {

int RunCommand(const char* command, CommandLine& command_line, int argc, char** argv,
               const std::function<int()>& body) {
  try {
    // Parsing too runs code that may throw (the options' callbacks allocate): inside the try.
    switch (command_line.Parse(argc, argv)) {
      case CommandLineOutcome::kRun:
        break;
      case CommandLineOutcome::kHelpShown:
        return kExitOk;
      case CommandLineOutcome::kUsageError:
        return kExitBadInput;
    }
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: internal error: out of memory\n", command);
    return kExitInternalError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", command, e.what());
    return kExitInternalError;
  } catch (...) {
    std::fprintf(stderr, "%s: internal error: an unknown exception\n", command);
    return kExitInternalError;
  }
}

}  // namespace wg2
