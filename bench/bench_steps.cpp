// Whole time steps: particle-steps per second of dense dry beds for each law, search and
// precision (one thread unless OMP_NUM_THREADS says otherwise).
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

BENCHMARK_MAIN();
