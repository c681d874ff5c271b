// CSV tables of numbers at the boundary (logs, estimates, torque profiles; docs/conventions.md section 8): a header
// line of column names, then one row of numbers per line. The reader refuses anything else with
// InputError "file:line: column: reason". Numbers are written in the shortest form that reads back
// to the same double (std::to_chars), so a file written here and read back gives bit-identical values.
//
// Accepted: fields separated by ',', spaces around a field, LF or CRLF line ends, a UTF-8
// byte-order mark before the header (skipped), blank lines and lines starting with '#' (skipped).
// CR-only line ends (old Mac OS) are refused with a message that says so. "nan", "inf", "-inf" are read only where a table allows them
// (CsvReadOptions::allow_non_finite): a recorded log may carry a sensor's NaN, which the observer
// then flags; a torque profile may not.
#ifndef WG2_OBSERVER_IO_CSV_H_
#define WG2_OBSERVER_IO_CSV_H_

#include <string>
#include <string_view>
#include <vector>

namespace wg2 {

struct CsvTable {
  std::string source;                // file name in messages
  std::vector<std::string> columns;  // header names, in file order
  std::vector<double> values;        // row-major, rows() x columns.size()
  std::vector<int> lines;            // 1-based file line of each row

  int rows() const { return static_cast<int>(lines.size()); }
  int cols() const { return static_cast<int>(columns.size()); }
  double at(int row, int col) const { return values[static_cast<size_t>(row) * columns.size() + col]; }
  // Index of the column named `name`, or -1.
  int FindColumn(std::string_view name) const;
  // Index of the column named `name`; throws InputError(source, header line, name, "missing column").
  int RequireColumn(std::string_view name) const;
  // Line of the header (for messages about columns).
  int header_line = 1;
};

struct CsvReadOptions {
  bool allow_non_finite = false;
};

CsvTable ParseCsv(std::string_view text, const std::string& source, const CsvReadOptions& options = {});
CsvTable ReadCsvFile(const std::string& path, const CsvReadOptions& options = {});

// Appends the shortest decimal form of v that reads back to v ("nan", "inf", "-inf" when not finite).
void AppendCsvNumber(double v, std::string* out);

// Builds a CSV text row by row; write it with WriteFileAtomically (observer/io/atomic_file.h).
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& columns);
  // Appends one row; `values` must have one entry per column (checked: std::invalid_argument).
  void AddRow(const std::vector<double>& values);
  // Appends one row from a pointer to cols() numbers.
  void AddRow(const double* values);
  int cols() const { return cols_; }
  const std::string& text() const { return text_; }

 private:
  int cols_;
  std::string text_;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_CSV_H_
