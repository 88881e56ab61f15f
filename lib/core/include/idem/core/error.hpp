// Typed errors, one per kind, each carrying the process exit code of docs/command-line.md.
// They are thrown anywhere and caught once, in the tool runner (idem/io/tool.hpp), which prints
// "tool: message" on stderr and exits with code().
#pragma once

#include <stdexcept>
#include <string>

namespace idem {

enum class ExitCode : int {
  kSuccess = 0,
  kUsage = 1,        // bad flag, bad configuration, stage not built
  kInput = 2,        // missing or unreadable file, wrong schema, corrupt data
  kNumerical = 3,    // NaN, instability, unresolvable overlap
  kInterrupted = 130,
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// A command-line problem: unknown flag, missing argument, wrong number of inputs.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& m) : Error(ExitCode::kUsage, m) {}
};

// A configuration problem: unknown key, wrong type, value out of range, inconsistent settings.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& m) : Error(ExitCode::kUsage, m) {}
};

// A capability that is planned but not built yet. Exits like a usage error: asking for it is
// a request the tool cannot honour, and it must never pretend to have done the work.
class NotBuiltError : public Error {
 public:
  explicit NotBuiltError(const std::string& m) : Error(ExitCode::kUsage, m) {}
};

// Input/output: missing file, unreadable data, write failure.
class IoError : public Error {
 public:
  explicit IoError(const std::string& m) : Error(ExitCode::kInput, m) {}
};

// A file that opens but is not what it should be: wrong schema, version, shape or contents.
class SchemaError : public Error {
 public:
  explicit SchemaError(const std::string& m) : Error(ExitCode::kInput, m) {}
};

// A numerical failure: NaN or inf, instability, overlap beyond the level set's band.
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& m) : Error(ExitCode::kNumerical, m) {}
};

// SIGINT or SIGTERM received; long loops throw it from check_interrupt().
class Interrupted : public Error {
 public:
  Interrupted() : Error(ExitCode::kInterrupted, "interrupted") {}
};

}  // namespace idem
