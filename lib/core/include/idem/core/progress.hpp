// Progress for long loops, in the spirit of PBRT's ProgressReporter: the loop says how far it
// is; this decides how to show it. On a terminal one line is redrawn (percent, rate, ETA); on a
// pipe or file a plain line is printed every `interval` seconds; with -q nothing is printed.
// Each update also checks for an interrupt (SIGINT), so a long loop stops cleanly.
//
// Lines read "tool: label: 61.7%  12.3k/20k  1.2k steps/s  ETA 6 s" and, at the end,
// "tool: label: done, 20k steps in 16 s (1.2k steps/s)"; a label equal to the tool's name (or
// empty) is left out, so that simulate's own loop reads "simulate: 61.7% …".
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "idem/core/timer.hpp"

namespace idem {

class Progress {
 public:
  // total: number of work units; label: what they are ("slices", "steps"); unit: rate name.
  Progress(std::string label, std::int64_t total, std::string unit = "");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Adds `n` completed units (thread-safe) and may redraw. Throws Interrupted on a signal.
  void advance(std::int64_t n = 1);
  // The same without the interrupt check, for a loop that takes interrupts on all MPI ranks at
  // once (a rank leaving a collective loop alone would leave the others waiting).
  void count(std::int64_t n = 1);
  // Sets the completed count (monotone use only).
  void set(std::int64_t done);
  // Prints the final line ("label: done, N units in T s").
  void finish();

  // Seconds between plain (non-terminal) lines; default 10.
  static void set_plain_interval(double seconds);

 private:
  void maybe_print(bool force);
  std::string prefix() const;
  std::string line() const;

  std::string label_, unit_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  Timer timer_;
  double last_print_ = -1.0;
  bool terminal_;
  bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace idem
