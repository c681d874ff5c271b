#include "observer/io/command_line.h"

#include <CLI/CLI.hpp>

namespace wg2 {

CommandOption& CommandOption::Required() {
  option_->required();
  return *this;
}

CommandOption& CommandOption::Delimiter(char separator) {
  option_->delimiter(separator);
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

CommandLine::CommandLine(const std::string& description)
    : owned_app_(std::make_unique<CLI::App>(description)), app_(owned_app_.get()) {}

CommandLine::CommandLine(CLI::App* subcommand) : app_(subcommand) {}

CommandLine::~CommandLine() = default;

CommandOption CommandLine::AddOption(const std::string& name, std::string& value,
                                     const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, double& value, const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, int& value, const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, unsigned long& value,
                                     const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, std::vector<std::string>& value,
                                     const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddOption(const std::string& name, std::vector<double>& value,
                                     const std::string& help) {
  return CommandOption(app_->add_option(name, value, help));
}

CommandOption CommandLine::AddFlag(const std::string& name, bool& value, const std::string& help) {
  return CommandOption(app_->add_flag(name, value, help));
}

CommandLine& CommandLine::AddSubcommand(const std::string& name, const std::string& description) {
  subcommands_.push_back(std::unique_ptr<CommandLine>(new CommandLine(app_->add_subcommand(name, description))));
  return *subcommands_.back();
}

void CommandLine::RequireSubcommand() { app_->require_subcommand(1); }

bool CommandLine::parsed() const { return app_->parsed(); }

CommandLineOutcome CommandLine::Parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints --help on stdout and a usage error on stderr, and says which by its exit code.
    return app_->exit(e) == 0 ? CommandLineOutcome::kHelpShown : CommandLineOutcome::kUsageError;
  }
  return CommandLineOutcome::kRun;
}

}  // namespace wg2
