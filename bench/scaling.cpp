// Cost growth: particle-steps per second and peak memory per particle of a dense dry bed from
// 1e3 to 1e6 particles (one process per size; see bench/scaling.sh).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common.hpp"

namespace {
double peak_rss_bytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) * 1024.0;
}

template <class Real>
int run(long n, long steps, int threads, bool reserve) {
    using namespace wetdem;
    scene<precision<Real>, contact::hertz_mindlin<>, integrate::velocity_verlet<>, neighbour::verlet_list<>> s;
    const double before = peak_rss_bytes();
    const int side = int(std::lround(std::cbrt(double(n))));
    if (reserve) s.reserve(std::size_t(side) * std::size_t(side) * std::size_t(side));
    bench::dense_block(s, side);
    s.neighbour_search().set_skin(0.2e-3 * units::metres);
    set_threads(threads);
    s.prepare();
    s.run(50);  // start-up transient
    const auto t0 = std::chrono::steady_clock::now();
    s.run(std::size_t(steps));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rss = peak_rss_bytes() - before;
    std::printf("{\"particles\": %zu, \"steps\": %ld, \"threads\": %d, \"precision\": \"%s\", "
                "\"particle_steps_per_second\": %.4g, \"peak_bytes_per_particle\": %.0f, "
                "\"mean_contacts\": %.3f, \"list_entries_per_particle\": %.3f, \"reserved\": %s}\n",
                s.size(), steps, max_threads(), sizeof(Real) == 4 ? "float" : "double",
                double(s.size()) * double(steps) / secs, rss / double(s.size()), s.mean_contacts(),
                double(s.pairs().size()) / double(s.size()), reserve ? "true" : "false");
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    long n = 27000, steps = 200;
    int threads = 1;
    bool single = false, reserve = true;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--particles")) n = std::atol(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--steps")) steps = std::atol(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--precision")) single = !std::strcmp(argv[i + 1], "float");
        else if (!std::strcmp(argv[i], "--reserve")) reserve = !std::strcmp(argv[i + 1], "yes");
        else {
            std::fprintf(stderr, "usage: scaling [--particles N] [--steps S] [--threads T] [--precision double|float] [--reserve yes|no]\n");
            return 2;
        }
    }
    return single ? run<float>(n, steps, threads, reserve) : run<double>(n, steps, threads, reserve);
}
