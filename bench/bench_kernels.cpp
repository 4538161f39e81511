// Micro-benchmarks: one contact-law evaluation (ns per contact) for each law and precision, and
// one neighbour-list build (ns per listed pair) for each search; and the machine's cost of
// handing a cache line from one core to the other (what each line that two threads touch in a
// step costs a threaded pass) and each core's load latency through 256 KiB to 2 MiB.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>
#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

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

#if defined(__linux__)
/// The cores this process may run on, in ascending order.
std::vector<int> allowed_cores(const cpu_set_t& allowed) {
    std::vector<int> cores;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &allowed)) cores.push_back(c);
    return cores;
}
/// Binds the calling thread to core c.
void pin_to(int c) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
}
#endif

/// One cache line handed back and forth between a thread on each of two cores (the first two
/// the process may use): sec_per_handoff is half a round trip. On this project's machine it
/// has read 70 ns and, after the hypervisor moved the cores, 220 ns (docs/performance.md §3).
void cache_line_handoff(benchmark::State& st) {
#if defined(__linux__)
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    sched_getaffinity(0, sizeof allowed, &allowed);
    const std::vector<int> cpu = allowed_cores(allowed);
    if (cpu.size() < 2) {
        st.SkipWithError("needs two cores");
        return;
    }
    struct alignas(64) line {
        std::atomic<std::uint64_t> v{0};
    };
    line flag;
    constexpr std::uint64_t stop = ~std::uint64_t(0);
    std::thread partner([&] {
        pin_to(cpu[1]);
        for (std::uint64_t seen = 0;;) {  // answers every odd value with the next even one
            std::uint64_t v;
            while ((v = flag.v.load(std::memory_order_acquire)) == seen) {
            }
            if (v == stop) return;
            flag.v.store(v + 1, std::memory_order_release);
            seen = v + 1;
        }
    });
    pin_to(cpu[0]);
    constexpr std::uint64_t trips = 4096;
    std::uint64_t next = 0;
    for (auto _ : st) {
        for (std::uint64_t k = 0; k < trips; ++k) {
            flag.v.store(next + 1, std::memory_order_release);
            while (flag.v.load(std::memory_order_acquire) != next + 2) {
            }
            next += 2;
        }
    }
    flag.v.store(stop, std::memory_order_release);
    partner.join();
    pthread_setaffinity_np(pthread_self(), sizeof allowed, &allowed);
    st.counters["sec_per_handoff"] =
        benchmark::Counter(double(2 * trips), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
#else
    st.SkipWithError("Linux only (thread affinity)");
#endif
}

/// Latency of a dependent load chain through st.range(1) KiB (one load per 64-byte line, the
/// lines in one random cycle), on the st.range(0)-th core the process may use: sec_per_load.
/// It shows what each core's caches hold for this process. On this project's virtual machine
/// one core at times holds only about half the second-level cache of the other (768 KiB:
/// 9.8-12 ns against 5.4 ns; 1 MiB: 14 against 8.5 ns); a one-thread settle10k or drum10k run
/// on that core then took a third longer (docs/performance.md §3).
void pointer_chase(benchmark::State& st) {
#if defined(__linux__)
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    sched_getaffinity(0, sizeof allowed, &allowed);
    const std::vector<int> cores = allowed_cores(allowed);
    if (std::size_t(st.range(0)) >= cores.size()) {
        st.SkipWithError("no such core");
        return;
    }
    pin_to(cores[std::size_t(st.range(0))]);
    struct alignas(64) line {
        std::uint32_t next;
    };
    const std::size_t n = std::size_t(st.range(1)) * 1024 / sizeof(line);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    std::vector<line> lines(n);
    for (std::size_t i = 0; i < n; ++i) lines[order[i]].next = order[(i + 1) % n];
    std::uint32_t at = 0;
    for (std::size_t i = 0; i < n; ++i) at = lines[at].next;  // warm the caches
    constexpr std::uint64_t loads = 1 << 16;
    for (auto _ : st) {
        for (std::uint64_t k = 0; k < loads; ++k) at = lines[at].next;
        benchmark::DoNotOptimize(at);
    }
    pthread_setaffinity_np(pthread_self(), sizeof allowed, &allowed);
    st.counters["sec_per_load"] =
        benchmark::Counter(double(loads), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
#else
    st.SkipWithError("Linux only (thread affinity)");
#endif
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

// sec_per_handoff: one cache line from one core to the other (half a round trip)
BENCHMARK(cache_line_handoff)->Name("machine/cache_line_handoff")->UseRealTime();
// sec_per_load: one load of a dependent chain through the given KiB, on core 0 and core 1 of
// the process's set (what each core's caches hold)
BENCHMARK(pointer_chase)->Name("machine/pointer_chase")->ArgNames({"core", "KiB"})->ArgsProduct({{0, 1}, {256, 768, 2048}});

BENCHMARK_MAIN();
