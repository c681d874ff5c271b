// The options of a command, declared on variables and parsed by CLI11 behind this one interface:
//
//   wg2::CommandLine command_line{"Replay a recorded log through the certified observer."};
//   std::string log_path;
//   double filter_hz = 20.0;
//   command_line.AddOption("--log", log_path, "recorded log CSV").Required();
//   command_line.AddOption("--filter-hz", filter_hz, "low-pass cutoff [Hz]").ShowDefault();
//   return wg2::RunCommand("wg2-replay", command_line, argc, argv, [&] { ... });
//
// Why a layer: CLI11 (Debian 12's 2.1) is header-only, and its parser and help formatter cost about
// 13 s of compile per file that includes it (g++ -O3; 19 s under the sanitizers). Behind this class it is
// compiled once (observer/io/command_line.cc) instead of once per command. What CLI11 prints (usage,
// --help, its error messages) is unchanged.
//
// Each option is bound to a variable that must outlive the parse; the variable's value before parsing
// is the option's default. A list (std::vector) option takes the option once per value, and with
// Delimiter(',') also "1,2,3".
//
// What a given value must be, checked here so that no command can forget it (a refusal is a usage
// error, exit 1, naming the option and the value):
// - a number (double, int, unsigned long, and each element of a std::vector<double>) is written in
//   plain decimal: an optional sign (none for unsigned), digits with an optional point and, for
//   doubles, an optional exponent ("-2", "0.5", ".5", "1e-3"). Not "0x10", "inf", "nan", "1e",
//   " 1", "" nor an empty element ("0,,0", "0,0,"), and within the type's range (1e400 is no
//   double): every double given is finite. AtLeast(), Positive(), Range() ... narrow the range.
// - a text (std::string, and each element of a std::vector<std::string>) is not empty: an empty
//   path or name given on purpose is a mistake, not "use the default".
#ifndef WG2_OBSERVER_IO_COMMAND_LINE_H_
#define WG2_OBSERVER_IO_COMMAND_LINE_H_

#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace wg2 {

struct NumberRules;  // how a numeric option's values are split and checked (command_line.cc)

// One declared option, refined in place (each call returns the same option).
class CommandOption {
 public:
  CommandOption& Required();                     // the command line must give it
  CommandOption& Delimiter(char separator);      // a list option also splits each value at `separator`
  CommandOption& ShowDefault();                  // --help shows the variable's value before parsing
  CommandOption& Choices(const std::vector<std::string>& choices);  // the value must be one of them

  // The range of a numeric option's values (each element of a list); only for numeric options (a
  // std::logic_error otherwise). Bounds combine: Positive().AtMost(99) is (0, 99].
  CommandOption& AtLeast(double lo);         // >= lo
  CommandOption& Above(double lo);           // > lo
  CommandOption& AtMost(double hi);          // <= hi
  CommandOption& Below(double hi);           // < hi
  CommandOption& Range(double lo, double hi);  // [lo, hi]
  CommandOption& Positive() { return Above(0.0); }
  CommandOption& NonNegative() { return AtLeast(0.0); }

 private:
  friend class CommandLine;
  CommandOption(CLI::Option* option, NumberRules* rules) : option_(option), rules_(rules) {}
  CLI::Option* option_;  // owned by the CommandLine's parser
  NumberRules* rules_;   // owned by the CommandLine; null for a text option or a flag
};

// What parsing decided.
enum class CommandLineOutcome {
  kRun,         // the options are set: run the command
  kHelpShown,   // --help was given and printed on stdout
  kUsageError,  // CLI11's message and the usage are printed on stderr
};

class CommandLine {
 public:
  explicit CommandLine(const std::string& description);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  // `name` is "--long", "-s,--long", or a bare word for a positional argument; a flag named
  // "!--no-x" sets its variable to false.
  CommandOption AddOption(const std::string& name, std::string& value, const std::string& help);
  CommandOption AddOption(const std::string& name, double& value, const std::string& help);
  CommandOption AddOption(const std::string& name, int& value, const std::string& help);
  CommandOption AddOption(const std::string& name, unsigned long& value, const std::string& help);
  CommandOption AddOption(const std::string& name, std::vector<std::string>& value,
                          const std::string& help);
  CommandOption AddOption(const std::string& name, std::vector<double>& value, const std::string& help);
  CommandOption AddFlag(const std::string& name, bool& value, const std::string& help);

  // A subcommand ("wg2-model check"), owned by this command line; with RequireSubcommand(), exactly
  // one of them must be given.
  CommandLine& AddSubcommand(const std::string& name, const std::string& description);
  void RequireSubcommand();
  // After Parse(): whether this (sub)command was given.
  bool parsed() const;

  // Parses argc/argv into the bound variables; prints --help or a usage error itself.
  CommandLineOutcome Parse(int argc, char** argv);

 private:
  explicit CommandLine(CLI::App* subcommand);

  template <typename T>
  CommandOption AddNumber(const std::string& name, T& value, const std::string& help);
  CommandOption AddText(CLI::Option* option);

  std::unique_ptr<CLI::App> owned_app_;  // null for a subcommand, which its parent's parser owns
  CLI::App* app_;
  std::vector<std::unique_ptr<CommandLine>> subcommands_;
  std::vector<std::unique_ptr<NumberRules>> number_rules_;  // of this (sub)command's numeric options
};

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_COMMAND_LINE_H_
