// Command-line parsing for idem's tools. Flags are declared once (name, short form, value,
// help); the parser and --help both come from that declaration. An unknown or mistyped flag is a
// UsageError that names it and suggests the closest valid one.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace idem::cli {

struct Flag {
  std::string name;         // long form without dashes: "output"
  char short_name = 0;      // 'o', or 0 for none
  std::string value_name;   // "PATH"; empty for a switch that takes no value
  std::string help;         // one line
  bool repeatable = false;  // may be given several times (e.g. --set)
  // When non-empty, the flag is shorthand for `--set config_key=VALUE`.
  std::string config_key;
};

class Parsed {
 public:
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // The last value given for `name` (flags given once), or `fallback`.
  std::string get(const std::string& name, const std::string& fallback = "") const;
  // Every value given for `name`, in order.
  std::vector<std::string> all(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // The (flag, value) pairs in command-line order, for flags that map to config keys.
  const std::vector<std::pair<std::string, std::string>>& ordered() const { return ordered_; }

 private:
  friend Parsed parse(const std::vector<Flag>&, const std::vector<std::string>&);
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> ordered_;
};

// Parses args (without argv[0]). Throws UsageError on an unknown flag, a missing value, a value
// given to a switch, or a non-repeatable flag given twice.
Parsed parse(const std::vector<Flag>& flags, const std::vector<std::string>& args);

// The flag table for --help, aligned in two columns.
std::string format_flags(const std::vector<Flag>& flags);

}  // namespace idem::cli
