// Logging on stderr, prefixed with the tool's name. Under MPI only rank 0 prints, except
// errors, which every rank may report (prefixed with its rank).
#pragma once

#include <string>

#include "idem/core/strings.hpp"

namespace idem::log {

enum class Level { kQuiet = 0, kNormal = 1, kVerbose = 2 };

// Set once by the tool runner.
void set_tool_name(const std::string& name);
const std::string& tool_name();
void set_level(Level level);
Level level();
void set_rank(int rank, int size);
bool is_root();

// Plain messages (suppressed by -q), details (only with -v), warnings (always, on rank 0),
// errors (always, every rank).
void info_message(const std::string& message);
void debug_message(const std::string& message);
void warn_message(const std::string& message);
void error_message(const std::string& message);

template <class... A> void info(const A&... a) { info_message(cat(a...)); }
template <class... A> void debug(const A&... a) { if (level() >= Level::kVerbose) debug_message(cat(a...)); }
template <class... A> void warn(const A&... a) { warn_message(cat(a...)); }
template <class... A> void error(const A&... a) { error_message(cat(a...)); }

// True when stderr is a terminal (progress uses carriage returns then).
bool stderr_is_terminal();

// Clears a progress line left on the terminal before another message is printed.
void clear_progress_line();
void set_progress_line_active(bool active);

}  // namespace idem::log
