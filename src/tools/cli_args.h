// A small command-line parser for the `copycat` subcommands: `--name value`, `--flag`,
// positional arguments; unknown options are errors that list the known ones.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace copycat::cli {

class Args {
 public:
  struct Spec {
    std::string name;  // without "--"
    std::string help;
    bool takes_value = true;
    std::string default_value;  // shown in --help
  };

  Args(std::string command, std::string summary, std::vector<Spec> specs);

  // Throws copycat::InvalidArgument for an unknown option or a missing value.
  void Parse(const std::vector<std::string>& argv);
  // Parse, and with --help print the usage to stdout: returns false when the command
  // should stop there (exit 0).
  bool ParseOrPrintHelp(const std::vector<std::string>& argv);

  bool help() const { return help_; }
  std::string Usage() const;

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // Throws copycat::InvalidArgument naming the first option given that is not in `allowed`
  // (an option that `what`, e.g. "benchmark nn" or "--check", would ignore), and what it takes.
  void OnlyThese(const std::string& what, const std::vector<std::string>& allowed) const;
  // The same for options that only one mode takes, given without it: throws naming the first of
  // `options` given ("--partition goes with --launcher slurm").
  void GoesWith(const std::vector<std::string>& options, const std::string& what) const;
  std::string Get(const std::string& name) const;  // value (the last one given) or the spec's default
  std::vector<std::string> GetAll(const std::string& name) const;  // every value given, in order
  long GetInt(const std::string& name) const;
  double GetDouble(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  const Spec& Find(const std::string& name) const;

  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace copycat::cli
