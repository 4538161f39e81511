// Whole time steps: particle-steps per second of dense dry beds for each law, search and
// precision, and in a sheared periodic box (one thread unless OMP_NUM_THREADS says otherwise).
#include <benchmark/benchmark.h>

#include "common.hpp"

using namespace wetdem;

namespace {
template <class Scene>
void steps(benchmark::State& st) {
    Scene s;
    const int side = int(std::cbrt(double(st.range(0))) + 0.5);
    bench::dense_block(s, side);
    s.prepare();
    s.run(200);  // past the start-up transient
    for (auto _ : st) s.step();
    st.counters["particles"] = double(s.size());
    st.counters["particle_steps_per_s"] =
        benchmark::Counter(double(s.size()), benchmark::Counter::kIsIterationInvariantRate);
    st.counters["contacts_per_particle"] = s.mean_contacts();
}

/// The same dense lattice filling a periodic box (no walls, no gravity) in Lees-Edwards shear at
/// 10 1/s, the grains moving with the streaming profile: the cost of the images and of the
/// rebuilds the sliding faces bring.
template <class Scene>
void sheared_steps(benchmark::State& st) {
    Scene s;
    const int n = int(std::cbrt(double(st.range(0))) + 0.5);
    const auto m = s.add_material(bench::glass);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    const double r = 1e-3, a = 2 * r * (1 - 0.002), L = n * a, rate = 10.0;
    s.set_lees_edwards(bench::u::xyz(0, 0, 0) * bench::u::metres, bench::u::xyz(L, L, L) * bench::u::metres,
                       rate * bench::u::per_second);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> j(-0.0004 * r, 0.0004 * r);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                s.add_particle({bench::u::xyz((x + 0.5) * a + j(rng), (y + 0.5) * a + j(rng), (z + 0.5) * a + j(rng)) *
                                    bench::u::metres,
                                r * bench::u::metres, m});
    auto& v = s.particles().template column<field::velocity>();
    const auto& x = s.particles().template column<field::position>();
    for (std::size_t i = 0; i < s.size(); ++i) v[i] = Eigen::Vector3d(s.box().streaming_velocity(double(x[i][1])), 0, 0);
    s.set_time_step(5e-6 * bench::u::seconds);
    s.set_max_initial_overlap(0.01);
    s.prepare();
    s.run(200);
    const std::size_t builds = s.rebuilds();
    for (auto _ : st) s.step();
    st.counters["particles"] = double(s.size());
    st.counters["particle_steps_per_s"] =
        benchmark::Counter(double(s.size()), benchmark::Counter::kIsIterationInvariantRate);
    st.counters["contacts_per_particle"] = s.mean_contacts();
    st.counters["steps_per_rebuild"] = double(st.iterations()) / double(std::max<std::size_t>(1, s.rebuilds() - builds));
}

template <class Law, class Real = double, class Search = neighbour::verlet_list<>>
using dry = scene<precision<Real>, Law, integrate::velocity_verlet<>, Search>;
using HM = contact::hertz_mindlin<>;
}  // namespace

BENCHMARK(steps<dry<HM>>)->Name("step/hertz_mindlin/verlet/double")->Arg(1000)->Arg(27000)->Arg(125000);
BENCHMARK(steps<dry<HM, float>>)->Name("step/hertz_mindlin/verlet/float")->Arg(1000)->Arg(27000)->Arg(125000);
BENCHMARK(steps<dry<contact::hertz>>)->Name("step/hertz_frictionless/verlet/double")->Arg(1000)->Arg(27000);
BENCHMARK(steps<dry<contact::linear_spring_dashpot<>>>)->Name("step/linear_spring_dashpot/verlet/double")->Arg(1000)->Arg(27000);
BENCHMARK(steps<dry<HM, double, neighbour::linked_cells>>)->Name("step/hertz_mindlin/linked_cells/double")->Arg(1000)->Arg(27000);
BENCHMARK(steps<dry<HM, double, neighbour::brute_force>>)->Name("step/hertz_mindlin/brute_force/double")->Arg(1000);
BENCHMARK(sheared_steps<scene<contact::hertz_mindlin<>, boundary::lees_edwards>>)
    ->Name("step/hertz_mindlin/lees_edwards/double")
    ->Arg(1000)
    ->Arg(27000);

BENCHMARK_MAIN();
