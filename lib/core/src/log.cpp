#include "idem/core/log.hpp"

#include <unistd.h>

#include <cstdio>
#include <mutex>

namespace idem::log {
namespace {
std::string g_tool = "idem";
Level g_level = Level::kNormal;
int g_rank = 0;
int g_size = 1;
bool g_progress_active = false;
std::mutex g_mutex;

void emit(const char* kind, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_progress_active) {
    std::fputs("\r\033[K", stderr);
    g_progress_active = false;
  }
  if (g_size > 1)
    std::fprintf(stderr, "%s[%d]: %s%s\n", g_tool.c_str(), g_rank, kind, message.c_str());
  else
    std::fprintf(stderr, "%s: %s%s\n", g_tool.c_str(), kind, message.c_str());
  std::fflush(stderr);
}
}  // namespace

void set_tool_name(const std::string& name) { g_tool = name; }
const std::string& tool_name() { return g_tool; }
void set_level(Level level) { g_level = level; }
Level level() { return g_level; }
void set_rank(int rank, int size) {
  g_rank = rank;
  g_size = size;
}
bool is_root() { return g_rank == 0; }

void info_message(const std::string& m) {
  if (g_level >= Level::kNormal && g_rank == 0) emit("", m);
}
void debug_message(const std::string& m) {
  if (g_level >= Level::kVerbose && g_rank == 0) emit("", m);
}
void warn_message(const std::string& m) {
  if (g_rank == 0) emit("warning: ", m);
}
void error_message(const std::string& m) { emit("", m); }

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void clear_progress_line() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_progress_active) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    g_progress_active = false;
  }
}

void set_progress_line_active(bool active) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_progress_active = active;
}

}  // namespace idem::log
