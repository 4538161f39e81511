// Loops over particles: OpenMP when the loop is long enough and threads are available, a plain
// loop otherwise (entering an OpenMP region costs microseconds and an allocation, even with
// a false `if` clause).
#pragma once

#include <cstddef>
#include <limits>

#include "../config.hpp"

namespace wetdem {

/// A thread's own object in a per-thread array (index it by thread id), on cache lines of its
/// own: a thread growing its vector writes the vector's size, and two threads' sizes in one line
/// would make each write stall the other (false sharing).
template <class T>
struct alignas(64) thread_slot {
    T value{};
};

/// True when a loop over n particles should run on several threads.
inline bool use_threads(std::size_t n) noexcept { return n >= parallel_min_particles && max_threads() > 1; }

template <class F>
inline void parallel_for(std::size_t n, F&& f) {
#if defined(_OPENMP)
    if (use_threads(n)) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) f(i);
        return;
    }
#endif
    for (std::size_t i = 0; i < n; ++i) f(i);
}

/// max over i of f(i) (f returns a floating-point value >= 0, or NaN); NaN if any f(i) is NaN.
/// A plain max and a running sum that a NaN poisons (a sum of values >= 0 overflows at worst to
/// +inf, never to NaN): one register instead of an integer count, so that the loop keeps its
/// pointers in registers.
template <class T, class F>
inline T parallel_max(std::size_t n, F&& f) {
    T worst = T(0), sum = T(0);
#if defined(_OPENMP)
    if (use_threads(n)) {
#pragma omp parallel for schedule(static) reduction(max : worst) reduction(+ : sum)
        for (std::size_t i = 0; i < n; ++i) {
            const T v = f(i);
            worst = v > worst ? v : worst;
            sum += v;
        }
        return sum != sum ? std::numeric_limits<T>::quiet_NaN() : worst;
    }
#endif
    for (std::size_t i = 0; i < n; ++i) {
        const T v = f(i);
        worst = v > worst ? v : worst;
        sum += v;
    }
    return sum != sum ? std::numeric_limits<T>::quiet_NaN() : worst;
}

}  // namespace wetdem
