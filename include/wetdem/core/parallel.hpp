// Loops over particles: on the thread team (core/thread_team.hpp) when the loop is long enough
// and threads are available, a plain loop otherwise.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "../config.hpp"
#include "thread_team.hpp"

namespace wetdem {

/// A thread's own object in a per-thread array (index it by thread id), on cache lines of its
/// own: a thread growing its vector writes the vector's size, and two threads' sizes in one line
/// would make each write stall the other (false sharing).
template <class T>
struct alignas(64) thread_slot {
    T value{};
};

/// How a scene's threaded contact and bridge passes split the particles over the threads
/// (scene::set_thread_balance).
enum class thread_balance {
    /// Ranges of equal shares of the rows' work estimate: the same split in every run, so a run
    /// on k threads repeats bit for bit.
    fixed,
    /// Shares that follow each thread's measured speed: at every list build a thread's share
    /// moves halfway to its work per second over the passes since the last build, as a fraction
    /// of all the threads'. For cores that run at different speeds (a virtual machine whose
    /// host runs other work beside one of its cores). The split then depends on the timings:
    /// runs on k threads differ by round-off (as runs on different thread counts do).
    measured
};

namespace detail {
/// The particle loops' split (set_loop_shares): empty, or for k threads k + 1 increasing bounds
/// from 0 to 1.
inline std::vector<double> loop_bounds;
/// Exact first indices for loops over loop_split_n items (set_loop_split): empty, or k + 1.
inline std::vector<std::size_t> loop_split;
inline std::size_t loop_split_n = 0;
}  // namespace detail

/// The particle loops whose result does not depend on their split (part_begin) give thread t
/// the fraction shares[t] of the particles. Shares for another thread count than the team's
/// are ignored. Call only between passes.
inline void set_loop_shares(const std::vector<double>& shares) {
    auto& b = detail::loop_bounds;
    b.assign(shares.size() + 1, 0.0);
    for (std::size_t t = 0; t < shares.size(); ++t) b[t + 1] = b[t] + shares[t];
    for (auto& x : b) x /= b.back();
    detail::loop_split.clear();
}
/// The same with exact bounds for loops over n items: thread t takes [first[t], first[t + 1])
/// (first[0] = 0, first[k] = n, increasing), loops over another count the same fractions. A
/// scene publishes the ranges its threaded contact pass owns at each list build, so that the
/// build's particle loops (its finite-state check, the sort's gather) touch each particle's
/// lines on the core whose pass works on it (on settle10k the pass splits at 4 460-4 960 of
/// 10 000 particles; a serial check before each build left thread 1's first pass after it
/// 330-350 against 186 us).
inline void set_loop_split(std::size_t n, const std::vector<std::size_t>& first) {
    std::vector<double> shares;
    for (std::size_t t = 0; t + 1 < first.size(); ++t) shares.push_back(double(first[t + 1] - first[t]));
    if (n == 0 || shares.empty()) return;
    set_loop_shares(shares);
    detail::loop_split = first;
    detail::loop_split_n = n;
}
/// Back to equal parts (n t / k).
inline void clear_loop_shares() noexcept {
    detail::loop_bounds.clear();
    detail::loop_split.clear();
}

/// First index of thread t's part of [0, n) on k threads: n t / k, or n times the shares of
/// the threads below t where set_loop_shares gave shares for k threads (the exact bounds of
/// set_loop_split for its n). Only for loops whose result is the same for any split (each
/// index written once, a maximum).
inline std::size_t part_begin(std::size_t n, std::size_t t, std::size_t k) noexcept {
    if (t == 0) return 0;
    if (t >= k) return n;
    const auto& f = detail::loop_split;
    if (f.size() == k + 1 && detail::loop_split_n == n) return f[t];
    const auto& b = detail::loop_bounds;
    if (b.size() != k + 1) return n * t / k;
    return std::min(n, std::size_t(double(n) * b[t]));
}

/// True when a loop over n particles should run on several threads.
inline bool use_threads(std::size_t n) noexcept { return n >= parallel_min_particles && max_threads() > 1; }

/// f(i) for i in [0, n); with threads, thread t of k takes [part_begin(n, t, k),
/// part_begin(n, t + 1, k)) (n t / k unless loop shares are set).
template <class F>
inline void parallel_for(std::size_t n, F&& f) {
    if (use_threads(n)) {
        parallel_region([&](std::size_t t, std::size_t k) {
            for (std::size_t i = part_begin(n, t, k), e = part_begin(n, t + 1, k); i < e; ++i) f(i);
        });
        return;
    }
    for (std::size_t i = 0; i < n; ++i) f(i);
}

/// The bit pattern of |v| as an unsigned integer: for v >= 0 ordered as the values, and every
/// NaN above +inf. A max over these is an integer max, which the compiler vectorises (a
/// floating-point max that must keep NaN is not), and it keeps a NaN.
template <class T>
WETDEM_ALWAYS_INLINE auto magnitude_bits(T v) noexcept {
    using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
    static_assert(sizeof(T) == sizeof(U));
    U b;
    std::memcpy(&b, &v, sizeof(T));
    return U(b & (std::numeric_limits<U>::max() >> 1));
}
/// The value magnitude_bits() came from (NaN for any NaN).
template <class T, class U>
WETDEM_ALWAYS_INLINE T from_magnitude_bits(U b) noexcept {
    T v;
    std::memcpy(&v, &b, sizeof(T));
    return v;
}

/// max over i in [i0, i1) of g(i), each a value >= 0 or NaN (NaN if any is): an integer max
/// of magnitude bits, which vectorises.
template <class T, class G>
WETDEM_ALWAYS_INLINE T max_over(std::size_t i0, std::size_t i1, G&& g) noexcept {
    decltype(magnitude_bits(T(0))) most = 0;
    for (std::size_t i = i0; i < i1; ++i) {
        const auto b = magnitude_bits(T(g(i)));
        most = b > most ? b : most;
    }
    return from_magnitude_bits<T>(most);
}

/// max of g(a, b) over [i0, i1) cut at the multiples of `block` (the first and last pieces
/// may be shorter): the one loop of parallel_max_blocks' serial and threaded paths and of a
/// thread's part of a pass (integrate::detail::kick_drift_part).
template <class T, class G>
T max_over_blocks(std::size_t i0, std::size_t i1, std::size_t block, G&& g) {
    decltype(magnitude_bits(T(0))) worst = 0;
    for (std::size_t a = i0, b = std::min(i1, (i0 / block + 1) * block); a < i1; a = b, b = std::min(i1, b + block)) {
        const auto v = magnitude_bits(g(a, b));
        worst = v > worst ? v : worst;
    }
    return from_magnitude_bits<T>(worst);
}

/// max over the blocks [b0, b1) (block b is [b * block, min(n, (b + 1) * block))) of g(i0, i1),
/// g a local copy of parallel_max_blocks' f.
template <class T, class F>
T max_blocks(std::size_t n, std::size_t block, std::size_t b0, std::size_t b1, F g) {
    return max_over_blocks<T>(std::min(n, b0 * block), std::min(n, b1 * block), block, g);
}

/// max over the blocks [i0, i1) of [0, n) (each at most `block` long, in order) of
/// f(i0, i1), a value >= 0 or NaN; NaN if any block gives NaN. Blocks let a loop run as a few
/// short passes that each vectorise, with the data still in the first-level cache. With
/// threads, thread t of k takes the blocks [part_begin(nb, t, k), part_begin(nb, t + 1, k)).
template <class T, class F>
inline T parallel_max_blocks(std::size_t n, std::size_t block, const F& f) {
    const std::size_t nb = (n + block - 1) / block;
    if (use_threads(n)) {
        // one atomic max per thread (a max does not depend on the order)
        std::atomic<decltype(magnitude_bits(T(0)))> worst{0};
        parallel_region([&](std::size_t t, std::size_t k) {
            const auto v = magnitude_bits(max_blocks<T>(n, block, part_begin(nb, t, k), part_begin(nb, t + 1, k), f));
            for (auto w = worst.load(std::memory_order_relaxed); v > w && !worst.compare_exchange_weak(w, v, std::memory_order_relaxed);) {
            }
        });
        return from_magnitude_bits<T>(worst.load(std::memory_order_relaxed));
    }
    return max_blocks<T>(n, block, 0, nb, f);
}

}  // namespace wetdem
