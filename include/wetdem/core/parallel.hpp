// Loops over particles: OpenMP when the loop is long enough and threads are available, a plain
// loop otherwise (entering an OpenMP region costs microseconds and an allocation, even with
// a false `if` clause).
#pragma once

#include <cstddef>
#include <limits>

#include "../config.hpp"

namespace wetdem {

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

/// max over i of f(i) (f returns a floating-point value; NaN wins).
template <class T, class F>
inline T parallel_max(std::size_t n, F&& f) {
    T worst = T(0);
    auto fold = [](T a, T b) { return (b != b || a != a) ? std::numeric_limits<T>::quiet_NaN() : (b > a ? b : a); };
#if defined(_OPENMP)
    if (use_threads(n)) {
#pragma omp parallel
        {
            T local = T(0);
#pragma omp for schedule(static) nowait
            for (std::size_t i = 0; i < n; ++i) local = fold(local, f(i));
#pragma omp critical(wetdem_parallel_max)
            worst = fold(worst, local);
        }
        return worst;
    }
#endif
    for (std::size_t i = 0; i < n; ++i) worst = fold(worst, f(i));
    return worst;
}

}  // namespace wetdem
