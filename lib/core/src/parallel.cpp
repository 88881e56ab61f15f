#include "idem/core/parallel.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <memory>
#include <thread>

namespace idem {
namespace {
std::unique_ptr<tbb::global_control> g_control;
int g_threads = 0;
}  // namespace

int set_thread_count(int threads) {
  if (threads <= 0) threads = static_cast<int>(tbb::info::default_concurrency());
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  if (threads <= 0) threads = 1;
  g_control.reset();
  g_control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<size_t>(threads));
  g_threads = threads;
  return threads;
}

int thread_count() {
  if (g_threads == 0) set_thread_count(0);
  return g_threads;
}

}  // namespace idem
