#include "idem/core/progress.hpp"

#include <cstdio>

#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"

namespace idem {
namespace {
double g_plain_interval = 10.0;
constexpr double kTerminalInterval = 0.2;
}  // namespace

void Progress::set_plain_interval(double seconds) { g_plain_interval = seconds; }

Progress::Progress(std::string label, std::int64_t total, std::string unit)
    : label_(std::move(label)),
      unit_(unit.empty() ? label_ : std::move(unit)),
      total_(total),
      terminal_(log::stderr_is_terminal()),
      enabled_(log::level() >= log::Level::kNormal && log::is_root()) {}

Progress::~Progress() {
  if (enabled_ && terminal_ && !finished_) log::clear_progress_line();
}

void Progress::advance(std::int64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  check_interrupt();
  maybe_print(false);
}

void Progress::count(std::int64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  maybe_print(false);
}

void Progress::set(std::int64_t done) {
  done_.store(done, std::memory_order_relaxed);
  check_interrupt();
  maybe_print(false);
}

std::string Progress::prefix() const {
  // Every line goes out as "tool: …": a label that is the tool's own name is not said twice.
  return label_.empty() || label_ == log::tool_name() ? std::string() : label_ + ": ";
}

std::string Progress::line() const {
  const double t = timer_.seconds();
  const auto done = done_.load();
  const double rate = t > 0 ? done / t : 0.0;
  char buf[256];
  if (total_ > 0) {
    const double frac = static_cast<double>(done) / static_cast<double>(total_);
    const double eta = rate > 0 ? (total_ - done) / rate : -1.0;
    std::snprintf(buf, sizeof buf, "%s%.1f%%  %s/%s  %s %s/s  ETA %s", prefix().c_str(),
                  100.0 * frac, format_count(static_cast<double>(done)).c_str(),
                  format_count(static_cast<double>(total_)).c_str(), format_count(rate).c_str(),
                  unit_.c_str(), format_duration(eta).c_str());
  } else {
    std::snprintf(buf, sizeof buf, "%s%s  %s %s/s", prefix().c_str(),
                  format_count(static_cast<double>(done)).c_str(), format_count(rate).c_str(),
                  unit_.c_str());
  }
  return buf;
}

void Progress::maybe_print(bool force) {
  if (!enabled_) return;
  const double t = timer_.seconds();
  const double interval = terminal_ ? kTerminalInterval : g_plain_interval;
  if (!force && last_print_ >= 0 && t - last_print_ < interval) return;
  if (!force && last_print_ < 0 && t < (terminal_ ? kTerminalInterval : g_plain_interval)) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  last_print_ = t;
  const std::string text = line();
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s: %s", log::tool_name().c_str(), text.c_str());
    std::fflush(stderr);
    log::set_progress_line_active(true);
  } else {
    log::info_message(text);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (terminal_) log::clear_progress_line();
  const double t = timer_.seconds();
  const auto done = done_.load();
  log::info(prefix(), "done, ", format_count(static_cast<double>(done)), " ", unit_, " in ",
            format_duration(t), t > 0 ? cat(" (", format_count(done / t), " ", unit_, "/s)") : "");
}

}  // namespace idem
