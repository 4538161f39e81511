// Micro-benchmarks: one contact-law evaluation (ns per contact) for each law and precision, and
// one neighbour-list build (ns per listed pair) for each search.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "common.hpp"

using namespace wetdem;

namespace {

template <class Law, class T>
void law_kernel(benchmark::State& st) {
    constexpr std::size_t n = 4096;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ov(1e-7, 2e-5), vel(-0.5, 0.5), un(-1, 1);
    std::vector<contact::pair_kinematics<T>> kin(n);
    for (auto& k : kin) {
        Eigen::Vector3d nrm(un(rng), un(rng), un(rng));
        k.normal = nrm.normalized().cast<T>();
        k.overlap = T(ov(rng));
        k.r_eff = T(5e-4);
        k.m_eff = T(5.2e-6);
        k.v_rel = vec3<T>(T(vel(rng)), T(vel(rng)), T(vel(rng)));
        k.w_rel = vec3<T>(T(10 * vel(rng)), T(10 * vel(rng)), T(10 * vel(rng)));
    }
    const material_si m = validate(bench::glass);
    interaction p{.restitution = 0.5, .friction = 0.5, .rolling_friction = 0.1};
    p.normal_stiffness = 1.0e4 * units::newtons_per_metre;
    const auto c = Law::template compile<T>(m, m, p);
    std::vector<typename Law::template state<T>> s(n);
    for (auto _ : st) {
        for (std::size_t i = 0; i < n; ++i) {
            const auto f = Law::evaluate(kin[i], c, s[i], T(5e-6));
            benchmark::DoNotOptimize(f);
        }
        benchmark::ClobberMemory();
    }
    // seconds per evaluation, printed with an SI prefix ("5.2n" = 5.2 ns)
    st.counters["sec_per_contact"] =
        benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

using HM = contact::hertz_mindlin<>;
using HMR = contact::hertz_mindlin<contact::rolling::epsd>;
using H = contact::hertz;
using HMA = contact::model<contact::normal::hertz, contact::tangential::coulomb_spring, contact::rolling::none,
                           contact::dashpot::as_integrated>;
using LS = contact::linear_spring_dashpot<>;
using L = contact::linear_frictionless;

template <class Search>
void neighbour_build(benchmark::State& st) {
    scene<contact::hertz, Search> s;
    bench::dense_block(s, int(st.range(0)));
    s.prepare();
    pair_topology topo;
    Search search;
    if constexpr (requires { search.set_skin(units::length{}); }) search.set_skin(0.2e-3 * units::metres);
    std::size_t pairs = 0;
    for (auto _ : st) {
        search.build(s.particles(), 0.0, topo);
        pairs += topo.size();
        benchmark::DoNotOptimize(topo.partner.data());
    }
    st.counters["pairs"] = double(topo.size());
    st.counters["sec_per_pair"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

// sec_per_contact: time of one evaluation of the law (kernel only, data in cache)
BENCHMARK(law_kernel<H, double>)->Name("law/hertz/double");
BENCHMARK(law_kernel<HM, double>)->Name("law/hertz_mindlin/double");
BENCHMARK(law_kernel<HMA, double>)->Name("law/hertz_mindlin_as_integrated/double");
BENCHMARK(law_kernel<HMR, double>)->Name("law/hertz_mindlin_epsd/double");
BENCHMARK(law_kernel<L, double>)->Name("law/linear/double");
BENCHMARK(law_kernel<LS, double>)->Name("law/linear_spring_dashpot/double");
BENCHMARK(law_kernel<H, float>)->Name("law/hertz/float");
BENCHMARK(law_kernel<HM, float>)->Name("law/hertz_mindlin/float");
BENCHMARK(law_kernel<LS, float>)->Name("law/linear_spring_dashpot/float");

// sec_per_pair: one full list build divided by the pairs it lists
BENCHMARK(neighbour_build<neighbour::brute_force>)->Name("search/brute_force")->Arg(10);
BENCHMARK(neighbour_build<neighbour::linked_cells>)->Name("search/linked_cells")->Arg(10)->Arg(30);
BENCHMARK(neighbour_build<neighbour::verlet_list<>>)->Name("search/verlet_list_skin_0.2mm")->Arg(10)->Arg(30);

BENCHMARK_MAIN();
