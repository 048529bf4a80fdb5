#pragma once
// Deterministic parallel loops: work is cut into fixed chunks independent of the thread
// count and partial sums are added in chunk order, so results are bit-identical for any
// number of threads. Runs on TBB (parallel.cpp), whose idle workers sleep instead of spinning
// on a shared, oversubscribed machine.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

namespace slam {

constexpr std::size_t kParallelChunk = 512;

/// chunk(c) for c in [0, chunks), on at most `threads` threads.
void parallel_chunks(std::size_t chunks, int threads,
                     const std::function<void(std::size_t)>& chunk);

/// fn(i) for i in [0, n), in parallel.
template <typename Fn>
void parallel_for(std::size_t n, int threads, Fn&& fn) {
  const std::size_t chunks = (n + kParallelChunk - 1) / kParallelChunk;
  parallel_chunks(chunks, threads, [&](std::size_t c) {
    const std::size_t end = std::min(n, (c + 1) * kParallelChunk);
    for (std::size_t i = c * kParallelChunk; i < end; ++i) fn(i);
  });
}

/// Sum over i in [0, n) of fn(acc, i) accumulating into a default-constructed Acc, which must
/// provide operator+=. The order of additions does not depend on `threads`.
template <typename Acc, typename Fn>
Acc parallel_reduce(std::size_t n, int threads, Fn&& fn) {
  const std::size_t chunks = (n + kParallelChunk - 1) / kParallelChunk;
  std::vector<Acc> partial(chunks);
  parallel_chunks(chunks, threads, [&](std::size_t c) {
    const std::size_t end = std::min(n, (c + 1) * kParallelChunk);
    Acc& acc = partial[c];
    for (std::size_t i = c * kParallelChunk; i < end; ++i) fn(acc, i);
  });
  Acc total;
  for (const Acc& a : partial) total += a;
  return total;
}

}  // namespace slam
