// wetdem: build-time configuration shared by every header.
#pragma once

#define WETDEM_VERSION_MAJOR 0
#define WETDEM_VERSION_MINOR 1
#define WETDEM_VERSION_PATCH 0

// OpenMP pragmas that vanish (without -Wunknown-pragmas noise) when the
// including project does not compile with OpenMP.
#include <cstddef>

#if defined(_OPENMP)
#include <omp.h>
#define WETDEM_PRAGMA(x) _Pragma(#x)
#define WETDEM_OMP(x) WETDEM_PRAGMA(omp x)
#else
#define WETDEM_OMP(x)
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

/// Loops over fewer particles than this run on one thread (a parallel region costs microseconds).
inline std::size_t parallel_min_particles = 4096;

/// Number of threads the parallel loops may use (1 without OpenMP).
inline int max_threads() noexcept {
#if defined(_OPENMP)
    return omp_get_max_threads();
#else
    return 1;
#endif
}

/// Threads in the current parallel region (1 outside one or without OpenMP).
inline int num_threads() noexcept {
#if defined(_OPENMP)
    return omp_get_num_threads();
#else
    return 1;
#endif
}

inline int thread_id() noexcept {
#if defined(_OPENMP)
    return omp_get_thread_num();
#else
    return 0;
#endif
}

inline void set_threads(int n) noexcept {
#if defined(_OPENMP)
    if (n > 0) omp_set_num_threads(n);
#else
    (void)n;
#endif
}

}  // namespace wetdem
