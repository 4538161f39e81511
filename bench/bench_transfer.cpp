// Liquid transfer: ns per transfer-law evaluation, and particle-steps/s of a dense bed as a dry
// scene (transfer::none), a wet scene holding no liquid, a wet scene of moist grains (one
// composition: the exchange has nothing to mix) and one of two liquids being mixed.
#include <benchmark/benchmark.h>

#include "common.hpp"

using namespace wetdem;
namespace u = wetdem::units;

namespace {
/// The paper's four laws on one contact of a water particle with a grain, with gravity (the
/// Washburn step then solves its implicit closed form by Newton's method).
void law(benchmark::State& st) {
    const transfer::parameters_si p = transfer::validate([] {
        transfer::parameters q;
        q.adhesion_volume = 1e-11 * u::cubic_metres;
        q.exchange_fraction = 0.05 * u::si::hertz;
        q.equalisation_rate = 1.0 * u::si::hertz;
        return q;
    }());
    transfer::contact c{};
    c.area = 1e-8, c.distance = 1.5e-3, c.rise = 0.7e-3, c.shear_rate = 3.0, c.dt = 1e-5, c.gravity = 9.81;
    c.giver_liquid = 5e-10, c.surface_tension = 0.0728, c.viscosity = 1e-3, c.density = 998;
    c.giver_is_fluid = true, c.receiver_liquid = 1e-10, c.receiver_capacity = 7e-10, c.grain_radius = 1e-3;
    c.permeability = 1e-9, c.receiver_solid = true, c.receiver_wetted = true, c.saturation_differs = true;
    c.v_min = 5e-10, c.p = &p;
    double s = 5e-4;
    for (auto _ : st) {
        c.penetration = s;
        c.flow = c.exchange = 0;
        transfer::paper_model<2>::apply(c);
        s = c.new_penetration < 0.1 ? c.new_penetration : 5e-4;
        benchmark::DoNotOptimize(c.flow);
    }
    st.counters["sec_per_evaluation"] =
        benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(law)->Name("transfer/law/paper_model");

/// One Mikami bridge force (eq. 3) with its rupture test, at gaps across the bridge's range.
void bridge_law(benchmark::State& st) {
    const auto b = contact::bridge::liquid_bridge::from_si(0.0728, 0.1);
    double gap = 0, sum = 0;
    for (auto _ : st) {
        sum += b.force(1e-3, 1.2e-3, gap, 1e-10 * (1.0 + 1e3 * gap));  // volume varies: no hoisting
        gap = gap < 4e-4 ? gap + 1e-6 : 0.0;
    }
    benchmark::DoNotOptimize(sum);
    st.counters["sec_per_contact"] =
        benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(bridge_law)->Name("bridge/law/mikami");

/// The same as the bridge pass evaluates it: holds() (Lian's rupture test without a cube root),
/// then holding_force() (no second rupture test).
void bridge_law_holding(benchmark::State& st) {
    const auto b = contact::bridge::liquid_bridge::from_si(0.0728, 0.1);
    double gap = 0, sum = 0;
    for (auto _ : st) {
        const double v = 1e-10 * (1.0 + 1e3 * gap);  // volume varies: no hoisting
        if (b.holds(1e-3, 1.2e-3, gap, v)) sum += b.holding_force(1e-3, 1.2e-3, gap, v);
        gap = gap < 4e-4 ? gap + 1e-6 : 0.0;
    }
    benchmark::DoNotOptimize(sum);
    st.counters["sec_per_contact"] =
        benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(bridge_law_holding)->Name("bridge/law/mikami_holding");

/// One Bingham suspension contact (eq. 4): shear rate, regularised stress, Rumpf force; on the
/// tangential slip, or (Layer, film_contact::layer) on the whole relative velocity.
template <bool Layer>
void suspension_law(benchmark::State& st) {
    const auto law = contact::suspension::bingham::from_si(20.0, 0.1, 0.5);
    const vec3<double> n(1.0, 0.0, 0.0);
    double vy = 0.01, sum = 0;
    for (auto _ : st) {
        const auto res = Layer ? contact::suspension::layer_force(law, vec3<double>(-0.002, vy, 0.001), 6e-4, 2e-5, 0.55, 5.0)
                               : contact::suspension::shear_force(law, n, vec3<double>(0.0, vy, 0.001), 6e-4, 2e-5, 0.55, 5.0);
        sum += res.force[1];
        vy = vy < 1.0 ? vy * 1.01 : 0.01;
    }
    benchmark::DoNotOptimize(sum);
    st.counters["sec_per_contact"] =
        benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(suspension_law<false>)->Name("suspension/law/bingham");
BENCHMARK(suspension_law<true>)->Name("suspension/law/bingham_layer");

using HM = contact::hertz_mindlin<>;
using dry = scene<HM>;
using wet = scene<HM, transfer::paper_model<2>>;
using wet_bridged = scene<HM, transfer::paper_model<2>, wet_contact::liquid_bridges>;

enum class fill { none, moist, mixed };

template <class Scene>
void steps(benchmark::State& st, fill f) {
    Scene s;
    const int side = int(std::cbrt(double(st.range(0))) + 0.5);
    if constexpr (Scene::wet) {
        s.set_liquids(liquid::water_cement_model());
        s.set_transfer({});
        bench::dense_block(s, side, 0.002, 1, [&](const particle& p, std::size_t k) {
            if (f == fill::none) {
                s.add_particle(p);
                return;
            }
            // half the capacity of a 1 mm gravel grain; with `mixed` every other grain holds paste
            const double v = 0.5 * liquid::gravel_example().of_particle(1e-3, 1e-3);
            const std::array<double, 2> c = f == fill::mixed && k % 2 ? std::array{0.6, 0.4} : std::array{1.0, 0.0};
            particle core = p;  // the core shrinks so that core + film is the block's 1 mm sphere
            core.radius = std::cbrt(1e-9 - 3 * v / (4 * 3.14159265358979323846)) * u::metres;
            s.add_particle(core, {v * u::cubic_metres, c, 1e-3 * u::metres});
        });
        s.set_absorption(material_id{0}, {1e-9 * u::square_metres, liquid::gravel_example(), 1e-3 * u::metres});
    } else {
        bench::dense_block(s, side);
    }
    s.prepare();
    s.run(200);
    for (auto _ : st) s.step();
    st.counters["particles"] = double(s.size());
    st.counters["particle_steps_per_s"] =
        benchmark::Counter(double(s.size()), benchmark::Counter::kIsIterationInvariantRate);
}
/// A dense bed of suspension particles (cores in cement paste at capacity, the outer spheres the
/// block's 1 mm spheres): every touching pair is a suspension contact (eq. 4), on the slip
/// (`Layer` false) or the whole relative velocity with the dry law on the cores (film_contact::layer).
template <bool Layer>
void wet_suspension(benchmark::State& st) {
    scene<HM, transfer::paper_model<2>, wet_contact::bridges_and_suspension> s;
    const int side = int(std::cbrt(double(st.range(0))) + 0.5);
    auto liquids = liquid::water_cement_model();
    s.set_liquids(liquids);
    s.set_transfer({});
    s.set_transfer_interval(std::size_t(1) << 40);
    s.set_suspension({.regularisation = 0.5 * u::seconds, .min_layer = 5e-6 * u::metres,
                      .films = Layer ? wet_contact::film_contact::layer : wet_contact::film_contact::elastic});
    bench::dense_block(s, side, 0.05, 1, [&](const particle& p, std::size_t) {
        particle core = p;
        core.radius = (1e-3 / 1.228) * u::metres;
        const double cap = liquid::cement_example().of_particle(units::si_value(core.radius), 1e-5);
        s.add_particle(core, {cap * u::cubic_metres, {0.6, 0.4}, 1e-5 * u::metres});
    });
    s.set_absorption(material_id{0}, {1e-13 * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
    s.set_max_initial_overlap(0.6);
    s.set_time_step(std::min(5e-6, 0.5 * units::si_value(s.critical_time_step())) * u::seconds);
    s.prepare();
    s.run(200);
    for (auto _ : st) s.step();
    st.counters["particles"] = double(s.size());
    st.counters["suspension_contacts"] = double(s.suspension_contact_count());
    st.counters["particle_steps_per_s"] =
        benchmark::Counter(double(s.size()), benchmark::Counter::kIsIterationInvariantRate);
}
void dry_bed(benchmark::State& st) { steps<dry>(st, fill::none); }
void wet_no_liquid(benchmark::State& st) { steps<wet>(st, fill::none); }
void wet_moist(benchmark::State& st) { steps<wet>(st, fill::moist); }
void wet_mixed(benchmark::State& st) { steps<wet>(st, fill::mixed); }
void wet_moist_bridged(benchmark::State& st) { steps<wet_bridged>(st, fill::moist); }
BENCHMARK(dry_bed)->Name("step/dry")->Arg(27000);
BENCHMARK(wet_no_liquid)->Name("step/wet/no_liquid")->Arg(27000);
BENCHMARK(wet_moist)->Name("step/wet/moist")->Arg(27000);
BENCHMARK(wet_mixed)->Name("step/wet/mixed")->Arg(27000);
BENCHMARK(wet_moist_bridged)->Name("step/wet/moist_bridges")->Arg(27000);
BENCHMARK(wet_suspension<false>)->Name("step/wet/suspension")->Arg(27000);
BENCHMARK(wet_suspension<true>)->Name("step/wet/suspension_layer")->Arg(27000);
}  // namespace

BENCHMARK_MAIN();
