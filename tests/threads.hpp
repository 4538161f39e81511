// Test helpers for the thread-count tests: run a scene's steps on a given number of threads,
// threading even a scene below parallel_min_particles (the tests compare small scenes on 1 and
// 2 threads), and read a column in id order.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <type_traits>
#include <vector>

#include <wetdem/config.hpp>
#include <wetdem/core/fields.hpp>

/// f() on `threads` threads, with even a small scene threaded; one thread again afterwards.
template <class F>
void on_threads(int threads, F&& f) {
    struct restore {
        std::size_t keep = wetdem::parallel_min_particles;
        ~restore() {
            wetdem::parallel_min_particles = keep;
            wetdem::set_threads(1);
        }
    } r;
    wetdem::set_threads(threads);
    wetdem::parallel_min_particles = 0;  // thread even this small scene
    f();
}

template <class Scene>
void run_on_threads(Scene& s, int threads, std::size_t steps) {
    on_threads(threads, [&] { s.run(steps); });
}

/// A column's values in the order of the particles' ids. The order of a scene's particles
/// depends on its thread count (on threads the spatial sort puts the particles next to the
/// threads' splits together); their ids do not.
template <class Field, class Scene>
auto in_id_order(const Scene& s) {
    const auto& id = s.particles().template column<wetdem::field::id>();
    const auto& c = s.particles().template column<Field>();
    std::vector<std::size_t> k(id.size());
    std::iota(k.begin(), k.end(), std::size_t(0));
    std::sort(k.begin(), k.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    std::vector<std::decay_t<decltype(c[0])>> out;
    out.reserve(k.size());
    for (const auto i : k) out.push_back(c[i]);
    return out;
}
