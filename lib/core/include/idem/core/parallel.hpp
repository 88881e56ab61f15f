// Thread count for every parallel loop (TBB). Set once by the tool runner from --threads or the
// IDEM_THREADS environment variable; 0 means all cores. Parallel code in idem is written so
// that, for a given thread count, results are bit-identical from run to run.
#pragma once

namespace idem {

// Limits TBB to `threads` worker threads (0: hardware concurrency). Returns the count in effect.
int set_thread_count(int threads);
int thread_count();

}  // namespace idem
