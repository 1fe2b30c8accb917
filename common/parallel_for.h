// The one worker pool: indices 0..n-1 handed out in order from a shared counter. Results must not
// depend on which thread ran what; callers write into slots by index and merge afterwards.
#pragma once

#include <cstddef>
#include <functional>

namespace ffd {

// Calls fn(i) for every i in [0, n) on up to `threads` threads (the calling thread is one of
// them; threads <= 1 runs everything on the caller, in order). On the first exception no further
// indices are handed out; calls already running finish, and that first exception is rethrown
// once every thread has joined.
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& fn);

}  // namespace ffd
