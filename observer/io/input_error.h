// The one error type for bad input at the project's boundary (model files, certificates, logs,
// command options). It carries where the problem is (file, line when known, field) and why; the
// commands print what() and exit with code 1 (docs/conventions.md section 8).
#ifndef WG2_OBSERVER_IO_INPUT_ERROR_H_
#define WG2_OBSERVER_IO_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace wg2 {

class InputError : public std::runtime_error {
 public:
  // line is 1-based; 0 when unknown (e.g. a field missing from a JSON document).
  InputError(std::string file, int line, std::string field, std::string reason)
      : std::runtime_error(Format(file, line, field, reason)),
        file_(std::move(file)),
        line_(line),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

  // "file:line: field: reason", leaving out the parts that are empty or unknown.
  static std::string Format(const std::string& file, int line, const std::string& field,
                            const std::string& reason) {
    std::string out = file;
    if (line > 0) out += ":" + std::to_string(line);
    if (!out.empty()) out += ": ";
    if (!field.empty()) out += field + ": ";
    return out + reason;
  }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string reason_;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_INPUT_ERROR_H_
