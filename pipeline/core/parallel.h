// ParallelFor: runs fn(i) for i in [0, n) on `threads` threads (static interleaved split:
// thread j takes i = j, j + threads, ...). Deterministic results are the caller's part: fn(i)
// must write only to slot i of its outputs and draw no shared random numbers. The first
// exception (by index) is rethrown after every thread has finished.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace rs {

template <class Fn>
void ParallelFor(size_t n, int threads, Fn fn) {
  const size_t t = std::max<size_t>(1, std::min<size_t>(threads > 0 ? threads : 1, n));
  if (t <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  auto run = [&](size_t j) {
    for (size_t i = j; i < n; i += t) {
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t j = 1; j < t; ++j) pool.emplace_back(run, j);
  run(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace rs
