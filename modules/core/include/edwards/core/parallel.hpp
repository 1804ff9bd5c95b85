#pragma once
#include <cstddef>
#include <functional>

namespace edwards {

// Threads for independent work (replicas, time origins, trajectories), with results that do not
// depend on the thread count: parallel_for(n, body) calls body(i) once for every i in [0, n),
// each i on exactly one thread, and returns when all are done. The body must write only to
// slots owned by its i (reductions are done afterwards by the caller, in index order), so the
// numbers are the same whether one thread or many run it; only the wall time changes.
//
// Partition: fixed contiguous blocks of indices per thread (thread t takes [t n / T, (t+1) n / T)):
// neighbouring indices (the contact loop's blocks of rows, ranges of grains) stay on one thread and
// in its cache. An exception thrown by a body is rethrown on the caller's thread (the first by
// index), after every thread has stopped.
//
// parallel_for_uneven, for bodies of unequal cost (FIRE maps of 10^3 to 10^5 steps, refused
// trials of none): thread t runs index t, then the indices from T up are handed out one at a
// time, in increasing order, to whichever thread is free. Which thread runs an index changes no
// number here either. After a body throws no new index is handed out; the exception of the
// smallest index that threw is rethrown once every thread stopped, and every index below it ran.
//
// The thread count: set_thread_count(k) (k >= 1), else the environment variable EDWARDS_THREADS,
// else std::thread::hardware_concurrency(). The CLI's --threads option sets it.
void set_thread_count(unsigned threads);
[[nodiscard]] unsigned thread_count();

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body);
// The same with an explicit thread count (tests compare 1 and 2 threads with this).
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body);

void parallel_for_uneven(std::size_t n, const std::function<void(std::size_t)>& body);
void parallel_for_uneven(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body);

}  // namespace edwards
