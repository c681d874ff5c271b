#include "observer/io/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <CLI/CLI.hpp>

namespace wg2 {

// The range of a numeric option's values and its list delimiter. CLI11 is not given the delimiter:
// its split drops empty elements, so "0,,0" would read as two values; the option's callback splits
// the text itself and refuses them.
struct NumberRules {
  std::string option;  // "--q", for the messages
  char delimiter = '\0';
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
};

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Whether `text` is a plain decimal number, whole: [+-]digits[.digits][e[+-]digits] with at least
// one digit before the exponent; `real` allows the point and the exponent, `sign` a leading +/-.
// strtod alone would also take "0x10", "inf", "nan" and leading blanks.
bool IsDecimal(const std::string& text, bool real, bool sign) {
  std::size_t i = 0;
  if (sign && i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  if (real && i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (real && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < text.size() && IsDigit(text[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == text.size();
}

std::string Quote(const std::string& text) { return "'" + text + "'"; }

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// "in [1, 99]", "> 0", "<= 1e+06": the range the rules allow.
std::string RangeText(const NumberRules& r) {
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi) {
    return "in " + std::string(r.lo_open ? "(" : "[") + Number(r.lo) + ", " + Number(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  if (has_lo) return (r.lo_open ? "> " : ">= ") + Number(r.lo);
  return (r.hi_open ? "< " : "<= ") + Number(r.hi);
}

// One value's text to a number of type T, or the reason why it is none (empty on success).
template <typename T>
std::string ParseOne(const std::string& text, T* out) {
  if (text.empty()) return "empty, not a number";
  constexpr bool kReal = std::is_floating_point_v<T>;
  constexpr bool kSigned = std::is_signed_v<T>;
  if (!IsDecimal(text, kReal, kSigned)) {
    return Quote(text) + (kReal ? " is not a decimal number" : " is not a whole decimal number") +
           (kSigned ? "" : " of at least 0");
  }
  errno = 0;
  if constexpr (kReal) {
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v)) return Quote(text) + " is beyond the range of a double";
    *out = v;
  } else if constexpr (kSigned) {
    const long long v = std::strtoll(text.c_str(), nullptr, 10);
    if (errno == ERANGE || v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
      return Quote(text) + " is beyond the range of an integer";
    }
    *out = static_cast<T>(v);
  } else {
    const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE || v > std::numeric_limits<T>::max()) {
      return Quote(text) + " is beyond the range of an unsigned integer";
    }
    *out = static_cast<T>(v);
  }
  return {};
}

template <typename T>
std::string CheckRange(T value, const std::string& text, const NumberRules& r) {
  const double v = static_cast<double>(value);
  const bool below = r.lo_open ? !(v > r.lo) : !(v >= r.lo);
  const bool above = r.hi_open ? !(v < r.hi) : !(v <= r.hi);
  if (below || above) return "must be " + RangeText(r) + ", got " + text;
  return {};
}

// The value of a scalar option; throws CLI::ValidationError naming the option.
template <typename T>
void ParseScalar(const CLI::results_t& results, const NumberRules& rules, T* value) {
  // CLI11 has already refused a repeated scalar option (its policy is Throw).
  const std::string& text = results.empty() ? std::string() : results.back();
  std::string why = ParseOne(text, value);
  if (why.empty()) why = CheckRange(*value, text, rules);
  if (!why.empty()) throw CLI::ValidationError(rules.option, why);
}

// The values of a list option: each occurrence of the option, split at the delimiter with empty
// elements kept (and refused); throws CLI::ValidationError naming the option and the element.
void ParseList(const CLI::results_t& results, const NumberRules& rules, std::vector<double>* values) {
  std::vector<double> parsed;
  for (const std::string& given : results) {
    std::size_t begin = 0, element = 0;
    while (true) {
      const std::size_t end = rules.delimiter == '\0' ? std::string::npos : given.find(rules.delimiter, begin);
      const std::string text = given.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
      ++element;
      double v = 0.0;
      std::string why = ParseOne(text, &v);
      if (why.empty()) why = CheckRange(v, text, rules);
      if (!why.empty()) {
        if (given != text) why = "element " + std::to_string(element) + " of " + Quote(given) + ": " + why;
        throw CLI::ValidationError(rules.option, why);
      }
      parsed.push_back(v);
      if (end == std::string::npos) break;
      begin = end + 1;
    }
  }
  *values = std::move(parsed);
}

void ParseValues(const CLI::results_t& r, const NumberRules& rules, double* v) { ParseScalar(r, rules, v); }
void ParseValues(const CLI::results_t& r, const NumberRules& rules, int* v) { ParseScalar(r, rules, v); }
void ParseValues(const CLI::results_t& r, const NumberRules& rules, unsigned long* v) {
  ParseScalar(r, rules, v);
}
void ParseValues(const CLI::results_t& r, const NumberRules& rules, std::vector<double>* v) {
  ParseList(r, rules, v);
}

}  // namespace

CommandOption& CommandOption::Required() {
  option_->required();
  return *this;
}

CommandOption& CommandOption::Delimiter(char separator) {
  if (rules_) {
    rules_->delimiter = separator;  // split by the option's callback, which keeps empty elements
  } else {
    option_->delimiter(separator);
  }
  return *this;
}

CommandOption& CommandOption::ShowDefault() {
  option_->capture_default_str();
  return *this;
}

CommandOption& CommandOption::Choices(const std::vector<std::string>& choices) {
  option_->check(CLI::IsMember(choices));
  return *this;
}

CommandOption& CommandOption::AtLeast(double lo) {
  if (!rules_) throw std::logic_error(option_->get_name() + ": a range needs a numeric option");
  rules_->lo = lo;
  rules_->lo_open = false;
  return *this;
}

CommandOption& CommandOption::Above(double lo) {
  AtLeast(lo);
  rules_->lo_open = true;
  return *this;
}

CommandOption& CommandOption::AtMost(double hi) {
  if (!rules_) throw std::logic_error(option_->get_name() + ": a range needs a numeric option");
  rules_->hi = hi;
  rules_->hi_open = false;
  return *this;
}

CommandOption& CommandOption::Below(double hi) {
  AtMost(hi);
  rules_->hi_open = true;
  return *this;
}

CommandOption& CommandOption::Range(double lo, double hi) { return AtLeast(lo).AtMost(hi); }

CommandLine::CommandLine(const std::string& description)
    : owned_app_(std::make_unique<CLI::App>(description)), app_(owned_app_.get()) {}

CommandLine::CommandLine(CLI::App* subcommand) : app_(subcommand) {}

CommandLine::~CommandLine() = default;

// As CLI11's add_option(name, variable) declares it (type name, value counts, default text, so
// that --help is unchanged), with this file's parser of the values instead of CLI11's.
template <typename T>
CommandOption CommandLine::AddNumber(const std::string& name, T& value, const std::string& help) {
  number_rules_.push_back(std::make_unique<NumberRules>());
  NumberRules* rules = number_rules_.back().get();
  const auto parse = [&value, rules](const CLI::results_t& results) {
    ParseValues(results, *rules, &value);
    return true;
  };
  CLI::Option* option = app_->add_option(name, parse, help, false, [&value] {
    return CLI::detail::checked_to_string<T, T>(value);
  });
  option->type_name(CLI::detail::type_name<T>());
  option->type_size(CLI::detail::type_count_min<T>::value, CLI::detail::type_count<T>::value);
  option->expected(CLI::detail::expected_count<T>::value);
  if constexpr (!std::is_arithmetic_v<T>) {
    // A list is one text per occurrence ("0,0"), split by ParseList. CLI11's own list forms ("0 0",
    // "[0,,0]") drop empty elements, so that "[0,,0]" read as two values; without them "[0,,0]"
    // reaches ParseList whole, which refuses it.
    option->allow_extra_args(false);
  }
  option->run_callback_for_default();
  rules->option = option->get_name();
  return CommandOption(option, rules);
}

CommandOption CommandLine::AddText(CLI::Option* option) {
  option->check(CLI::Validator(
      [](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); }, ""));
  return CommandOption(option, nullptr);
}

CommandOption CommandLine::AddOption(const std::string& name, std::string& value,
                                     const std::string& help) {
  return AddText(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, double& value, const std::string& help) {
  return AddNumber(name, value, help);
}

CommandOption CommandLine::AddOption(const std::string& name, int& value, const std::string& help) {
  return AddNumber(name, value, help);
}

CommandOption CommandLine::AddOption(const std::string& name, unsigned long& value,
                                     const std::string& help) {
  return AddNumber(name, value, help);
}

CommandOption CommandLine::AddOption(const std::string& name, std::vector<std::string>& value,
                                     const std::string& help) {
  return AddText(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, std::vector<double>& value,
                                     const std::string& help) {
  return AddNumber(name, value, help);
}

CommandOption CommandLine::AddFlag(const std::string& name, bool& value, const std::string& help) {
  return CommandOption(app_->add_flag(name, value, help), nullptr);
}

CommandLine& CommandLine::AddSubcommand(const std::string& name, const std::string& description) {
  subcommands_.push_back(std::unique_ptr<CommandLine>(new CommandLine(app_->add_subcommand(name, description))));
  return *subcommands_.back();
}

void CommandLine::RequireSubcommand() { app_->require_subcommand(1); }

bool CommandLine::parsed() const { return app_->parsed(); }

CommandLineOutcome CommandLine::Parse(int argc, char** argv) {
  // A usage error names the command, as every other error of the commands does ("wg2-simulate:
  // --tol: must be in ..."), then CLI11's pointer to --help.
  std::string program = argc > 0 && argv[0] != nullptr ? argv[0] : "";
  program = program.substr(program.find_last_of('/') + 1);
  app_->failure_message([program](const CLI::App*, const CLI::Error& e) {
    return (program.empty() ? "" : program + ": ") + std::string(e.what()) + "\nRun with --help for more information.\n";
  });
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints --help on stdout and a usage error on stderr, and says which by its exit code.
    return app_->exit(e) == 0 ? CommandLineOutcome::kHelpShown : CommandLineOutcome::kUsageError;
  }
  return CommandLineOutcome::kRun;
}

}  // namespace wg2
