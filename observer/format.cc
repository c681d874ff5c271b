#include "observer/format.h"

#include <cstdio>
#include <sstream>

namespace wg2 {

std::string FormatNumber(double value, int significant_digits) {
  std::ostringstream out;
  out.precision(significant_digits);
  out << value;
  return out.str();
}

DistinctNumbers FormatDistinct(double a, double b, int min_digits) {
  int digits = min_digits;
  DistinctNumbers out{FormatNumber(a, digits), FormatNumber(b, digits)};
  while (a != b && out.a == out.b && digits < 17) {
    ++digits;
    out = {FormatNumber(a, digits), FormatNumber(b, digits)};
  }
  return out;
}

std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

}  // namespace wg2
