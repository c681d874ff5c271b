#include "observer/io/csv.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(Trim(line.substr(start)));
      return fields;
    }
    fields.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool IsSkipped(std::string_view line) {
  const std::string_view t = Trim(line);
  return t.empty() || t.front() == '#';
}

// Parses the whole field as a double; from_chars refuses a leading '+', which people do write.
bool ParseNumber(std::string_view field, double* value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

std::string Quote(std::string_view s) {
  std::string out = "'";
  out += s.substr(0, 40);
  if (s.size() > 40) out += "...";
  return out + "'";
}

}  // namespace

int CsvTable::FindColumn(std::string_view name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(std::string_view name) const {
  const int index = FindColumn(name);
  if (index < 0) {
    std::string have;
    for (const std::string& c : columns) have += (have.empty() ? "" : ",") + c;
    throw InputError(source, header_line, std::string(name), "missing column (header: " + have + ")");
  }
  return index;
}

CsvTable ParseCsv(std::string_view text, const std::string& source, const CsvReadOptions& options) {
  CsvTable table;
  table.source = source;
  int line_number = 0;
  size_t pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    pos = end + 1;
    if (IsSkipped(line)) {
      if (end == text.size()) break;
      continue;
    }
    const std::vector<std::string_view> fields = SplitFields(line);
    if (!have_header) {
      for (size_t i = 0; i < fields.size(); ++i) {
        const std::string name(fields[i]);
        if (name.empty()) {
          throw InputError(source, line_number, "header",
                           "column " + std::to_string(i + 1) + " has no name");
        }
        double ignored = 0.0;
        if (ParseNumber(fields[i], &ignored)) {
          throw InputError(source, line_number, "header",
                           "the first line must name the columns, got the number " + Quote(name));
        }
        if (table.FindColumn(name) >= 0) {
          throw InputError(source, line_number, name, "duplicate column name");
        }
        table.columns.push_back(name);
      }
      table.header_line = line_number;
      have_header = true;
    } else {
      if (fields.size() != table.columns.size()) {
        throw InputError(source, line_number, "",
                         "expected " + std::to_string(table.columns.size()) + " fields, got " +
                             std::to_string(fields.size()));
      }
      for (size_t i = 0; i < fields.size(); ++i) {
        double value = 0.0;
        if (!ParseNumber(fields[i], &value)) {
          throw InputError(source, line_number, table.columns[i],
                           "not a number: " + Quote(fields[i]));
        }
        if (!std::isfinite(value) && !options.allow_non_finite) {
          throw InputError(source, line_number, table.columns[i],
                           "must be a finite number, got " + Quote(fields[i]));
        }
        table.values.push_back(value);
      }
      table.lines.push_back(line_number);
    }
    if (end == text.size()) break;
  }
  if (!have_header) throw InputError(source, 0, "", "empty file: no header line");
  return table;
}

CsvTable ReadCsvFile(const std::string& path, const CsvReadOptions& options) {
  return ParseCsv(ReadTextFile(path, kLogFile), path, options);
}

void AppendCsvNumber(double v, std::string* out) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), v);
  if (ec != std::errc()) throw std::logic_error("to_chars failed");  // 32 chars always suffice
  out->append(buffer, ptr);
}

CsvWriter::CsvWriter(const std::vector<std::string>& columns)
    : cols_(static_cast<int>(columns.size())) {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) text_ += ',';
    text_ += columns[i];
  }
  text_ += '\n';
}

void CsvWriter::AddRow(const std::vector<double>& values) {
  if (static_cast<int>(values.size()) != cols_) {
    throw std::invalid_argument("CsvWriter: row of " + std::to_string(values.size()) +
                                " values for " + std::to_string(cols_) + " columns");
  }
  AddRow(values.data());
}

void CsvWriter::AddRow(const double* values) {
  for (int i = 0; i < cols_; ++i) {
    if (i > 0) text_ += ',';
    AppendCsvNumber(values[i], &text_);
  }
  text_ += '\n';
}

}  // namespace wg2
