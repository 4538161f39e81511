// wetdem: build-time configuration shared by every header.
#pragma once

#define WETDEM_VERSION_MAJOR 0
#define WETDEM_VERSION_MINOR 1
#define WETDEM_VERSION_PATCH 0

// OpenMP, when the including project compiles with it, only gives the default thread count
// (max_threads()); the passes run on wetdem's own thread team (core/thread_team.hpp).
#include <cstddef>

#if defined(_OPENMP)
#include <omp.h>
#endif

#if defined(__GNUC__) || defined(__clang__)
#define WETDEM_ALWAYS_INLINE inline __attribute__((always_inline))
#define WETDEM_RESTRICT __restrict__
#define WETDEM_LIKELY(x) __builtin_expect(!!(x), 1)
#define WETDEM_UNLIKELY(x) __builtin_expect(!!(x), 0)
#define WETDEM_PREFETCH(p, write) __builtin_prefetch((p), (write))
#else
#define WETDEM_ALWAYS_INLINE inline
#define WETDEM_RESTRICT
#define WETDEM_LIKELY(x) (x)
#define WETDEM_UNLIKELY(x) (x)
#define WETDEM_PREFETCH(p, write) ((void)(p))
#endif

namespace wetdem {

/// Loops over fewer particles than this run on one thread (a pass on the threads costs about a
/// microsecond to start and end).
inline std::size_t parallel_min_particles = 4096;

namespace detail {
/// The thread's place in the pass it runs (core/thread_team.hpp): id and team size.
inline thread_local int team_id = 0;
inline thread_local int team_size = 1;
/// The thread count set by set_threads() (0: not set).
inline int threads_set = 0;
}  // namespace detail

/// Number of threads the parallel passes use: set_threads()'s, else OpenMP's (OMP_NUM_THREADS,
/// omp_set_num_threads) when the program is compiled with OpenMP, else 1.
inline int max_threads() noexcept {
    if (detail::threads_set > 0) return detail::threads_set;
#if defined(_OPENMP)
    return omp_get_max_threads();
#else
    return 1;
#endif
}

/// Threads in the pass this thread runs (1 outside one).
inline int num_threads() noexcept { return detail::team_size; }

/// This thread's id in the pass it runs (0 outside one, and for the thread that started it).
inline int thread_id() noexcept { return detail::team_id; }

/// The thread count of the parallel passes (n > 0; other values leave it as it is).
inline void set_threads(int n) noexcept {
    if (n <= 0) return;
    detail::threads_set = n;
#if defined(_OPENMP)
    omp_set_num_threads(n);
#endif
}

}  // namespace wetdem
