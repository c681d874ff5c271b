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

// The UTF-8 byte-order mark that spreadsheet programs put before the header: not part of the first
// column's name.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

// Refuses a carriage return that does not end a CRLF line: a file with CR-only line ends (old Mac
// OS) would otherwise read as one long header line, and the message would be about its columns.
void CheckLineEnds(std::string_view text, const std::string& source) {
  for (size_t cr = text.find('\r'); cr != std::string_view::npos; cr = text.find('\r', cr + 1)) {
    if (cr + 1 < text.size() && text[cr + 1] == '\n') continue;
    if (cr + 1 == text.size()) continue;  // a last CRLF cut short, or a final CR: harmless
    int line = 1;
    for (size_t k = 0; k < cr; ++k) line += text[k] == '\n';
    if (text.find('\n') == std::string_view::npos) {
      throw InputError(source, line, "", "line ends are CR only (old Mac); convert to LF");
    }
    throw InputError(source, line, "",
                     "a carriage return (CR) inside the line; lines must end with LF or CRLF");
  }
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
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  CheckLineEnds(text, source);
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
        // Only the file's first bytes may be a byte-order mark (skipped above); one inside a name
        // would make a column that no name typed by a person matches.
        if (name.find(kUtf8Bom) != std::string::npos) {
          throw InputError(source, line_number, "header",
                           "column " + std::to_string(i + 1) + " contains a byte-order mark (U+FEFF)");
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
