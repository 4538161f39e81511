// Test helper: run a scene's steps on a given number of threads, threading even a scene below
// parallel_min_particles (the thread-count tests compare small scenes on 1 and 2 threads).
#pragma once

#include <cstddef>
#include <wetdem/config.hpp>

template <class Scene>
void run_on_threads(Scene& s, int threads, std::size_t steps) {
    struct restore {
        std::size_t keep = wetdem::parallel_min_particles;
        ~restore() {
            wetdem::parallel_min_particles = keep;
            wetdem::set_threads(1);
        }
    } r;
    wetdem::set_threads(threads);
    wetdem::parallel_min_particles = 0;  // thread even this small scene
    s.run(steps);
}
