// The engine: neighbour searches agree, energy is conserved, wall forces and torques balance the
// particles' momentum, bad input is rejected with messages that name the parameter.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#include <wetdem/wetdem.hpp>

#include "errors.hpp"
#include "threads.hpp"

using namespace wetdem;
namespace u = wetdem::units;

namespace {
const material glass{2500.0 * u::kilograms_per_cubic_metre, 1.0e7 * u::pascals, 0.3, "glass"};

/// Random polydisperse packing in a box: radii in [rmin, rmax] placed without overlap, then every
/// radius inflated by `inflate` (relative) so that near neighbours touch.
template <class Scene>
void random_packing(Scene& s, material_id m, std::size_t n, double box, double rmin, double rmax, unsigned seed,
                    double inflate = 0.03) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ur(rmin, rmax), ux(rmax * (1 + inflate), box - rmax * (1 + inflate));
    std::vector<std::pair<Eigen::Vector3d, double>> placed;
    std::size_t tries = 0;
    while (placed.size() < n && ++tries < 1000 * n) {
        const Eigen::Vector3d x(ux(rng), ux(rng), ux(rng));
        const double r = ur(rng);
        bool ok = true;
        for (const auto& [y, q] : placed)
            if ((x - y).norm() < r + q) {
                ok = false;
                break;
            }
        if (!ok) continue;
        placed.push_back({x, r});
        s.add_particle({u::xyz(x[0], x[1], x[2]) * u::metres, r * (1 + inflate) * u::metres, m});
    }
    s.set_max_initial_overlap(inflate * (1 + rmax / rmin));  // the largest overlap inflation makes
}

template <class Scene>
std::set<std::pair<std::uint64_t, std::uint64_t>> touching_pairs(const Scene& s) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> out;
    const auto& p = s.particles();
    const auto& x = p.template column<field::position>();
    const auto& r = p.template column<field::radius>();
    const auto& id = p.template column<field::id>();
    const auto& t = s.pairs().topo;
    for (std::size_t i = 0; i + 1 < t.row.size(); ++i)
        for (auto k = t.row[i]; k < t.row[i + 1]; ++k) {
            const auto j = t.partner[k];
            if ((x[i] - x[j]).norm() < r[i] + r[j]) out.insert({std::min(id[i], id[j]), std::max(id[i], id[j])});
        }
    return out;
}

template <class Search, class Real = double>
std::set<std::pair<std::uint64_t, std::uint64_t>> contacts_with(unsigned seed, std::size_t n) {
    scene<precision<Real>, contact::hertz, Search> s;
    const auto m = s.add_material(glass);
    s.set_default_interaction({.restitution = 0.5});
    random_packing(s, m, n, 0.025, 0.5e-3, 2.0e-3, seed, 0.05);
    s.set_time_step(1e-6 * u::seconds);
    s.prepare();
    return touching_pairs(s);
}

/// The brute-force set of touching pairs, computed here without any library search.
template <class Scene>
std::set<std::pair<std::uint64_t, std::uint64_t>> reference_pairs(const Scene& s) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> out;
    const auto& p = s.particles();
    const auto& x = p.template column<field::position>();
    const auto& r = p.template column<field::radius>();
    const auto& id = p.template column<field::id>();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            if ((x[i] - x[j]).norm() < r[i] + r[j]) out.insert({std::min(id[i], id[j]), std::max(id[i], id[j])});
    return out;
}
}  // namespace

TEST_CASE("neighbour searches: brute force, linked cells and Verlet list give the same contacts") {
    const std::size_t n_contacts_min = 400;
    for (unsigned seed : {1u, 2u, 3u}) {
        CAPTURE(seed);
        const auto a = contacts_with<neighbour::brute_force>(seed, 1500);
        const auto b = contacts_with<neighbour::linked_cells>(seed, 1500);
        const auto c = contacts_with<neighbour::verlet_list<>>(seed, 1500);
        MESSAGE(a.size() << " contacts");
        CHECK(a.size() > n_contacts_min);  // a real test: many contacts
        CHECK(a == b);
        CHECK(a == c);
        // single precision: the searches read their own (float) copies of the columns
        const auto af = contacts_with<neighbour::brute_force, float>(seed, 1500);
        CHECK(af.size() > n_contacts_min);
        CHECK(af == contacts_with<neighbour::linked_cells, float>(seed, 1500));
        CHECK(af == contacts_with<neighbour::verlet_list<>, float>(seed, 1500));
    }
}

TEST_CASE("Verlet list keeps every contact while particles move, and rebuilds only on displacement") {
    scene<contact::hertz_mindlin<>, neighbour::verlet_list<>> s;
    const auto m = s.add_material(glass);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    random_packing(s, m, 800, 0.025, 0.5e-3, 1.5e-3, 9, 0.0);
    // random velocities: the packing stirs itself
    std::mt19937 rng(4);
    std::normal_distribution<double> nv(0.0, 0.2);
    for (auto& v : s.particles().column<field::velocity>()) v = Eigen::Vector3d(nv(rng), nv(rng), nv(rng));
    s.set_time_step(5e-6 * u::seconds);
    s.neighbour_search().set_skin(0.2e-3 * u::metres);
    s.prepare();
    for (int k = 0; k < 20; ++k) {
        s.run(50);
        CHECK(touching_pairs(s) == reference_pairs(s));
    }
    CHECK(s.rebuilds() > 1);
    CHECK(s.rebuilds() < 1000 / 2);
}

TEST_CASE("energy: an elastic frictionless box conserves total energy to 1e-4 over 1e5 velocity-Verlet steps") {
    scene<contact::model<contact::normal::hertz, contact::tangential::none, contact::rolling::none,
                         contact::dashpot::as_integrated>,
          integrate::velocity_verlet<>, neighbour::verlet_list<>>
        s;
    const auto m = s.add_material(glass);
    s.set_default_interaction({.restitution = 1.0, .friction = 0.0});
    const double box = 0.02;
    random_packing(s, m, 300, box, 0.6e-3, 1.2e-3, 5, 0.0);
    std::mt19937 rng(11);
    std::normal_distribution<double> nv(0.0, 0.3);
    for (auto& v : s.particles().column<field::velocity>()) v = Eigen::Vector3d(nv(rng), nv(rng), nv(rng));
    for (int d = 0; d < 3; ++d) {
        u::xyz n(d == 0, d == 1, d == 2), lo(0, 0, 0), hi(0, 0, 0);
        (&hi.x)[d] = box;
        s.add_wall(geometry::plane{lo * u::metres, n}, m);
        s.add_wall(geometry::plane{hi * u::metres, u::xyz(-n.x, -n.y, -n.z)}, m);
    }
    s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
    // 5 % of the Rayleigh step of the smallest sphere (docs/validation.md gives the drift at others)
    s.set_time_step(0.05 * s.critical_time_step());
    s.prepare();
    auto total = [&] {
        return (s.kinetic_energy() + s.potential_energy() + s.elastic_energy()).value();
    };
    const double e0 = total();
    double worst = 0;
    for (int k = 0; k < 100; ++k) {
        s.run(1000);
        worst = std::max(worst, std::abs(total() - e0) / std::abs(s.kinetic_energy().value()));
    }
    CHECK(s.steps() == 100000);
    CHECK(s.contact_count() > 0);
    CHECK(std::abs(total() - e0) / std::abs(e0) < 1e-4);
    MESSAGE("max relative energy drift over 1e5 steps: " << worst);
}

TEST_CASE("walls: a resting sphere loads a plane with its weight, and the torque balance of a turning drum") {
    SUBCASE("weight on a plane") {
        scene<contact::hertz_mindlin<>> s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.2, .friction = 0.5});
        const auto floor = s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m);
        s.add_particle({u::xyz(0.01, 0.02, 1.01e-3) * u::metres, 1e-3 * u::metres, m});
        s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        s.set_time_step(5e-6 * u::seconds);
        s.run(100000);
        const double w = 2500 * 4.0 / 3.0 * M_PI * 1e-9 * 9.81;
        CHECK(s.wall_force(floor).z().value() == doctest::Approx(-w).epsilon(1e-6).scale(0));
        // torque about the origin of the load at (0.01, 0.02): r x F
        CHECK(s.wall_torque(floor).x().value() == doctest::Approx(-0.02 * w).epsilon(1e-5).scale(0));
        CHECK(s.wall_torque(floor).y().value() == doctest::Approx(0.01 * w).epsilon(1e-5).scale(0));
    }
    SUBCASE("angular momentum balance in a rotating drum") {
        // d L_y / dt of the particles about the drum axis = torque of gravity + torque of the walls
        // on the particles (= - the torque the particles exert on the walls).
        using S = scene<contact::hertz_mindlin<>, neighbour::verlet_list<>>;
        S s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
        geometry::rigid_motion spin;
        spin.angular_velocity = u::xyz(0, 2.0, 0) * u::radians_per_second;
        std::vector<wall_id> walls;
        walls.push_back(s.add_wall(geometry::cylinder{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 1, 0), 0.02 * u::metres,
                                                      geometry::cylinder::side::inside},
                                   m, spin));
        walls.push_back(s.add_wall(geometry::plane{u::xyz(0, -0.005, 0) * u::metres, u::xyz(0, 1, 0)}, m, spin));
        walls.push_back(s.add_wall(geometry::plane{u::xyz(0, 0.005, 0) * u::metres, u::xyz(0, -1, 0)}, m, spin));
        for (double x = -0.015; x < 0.015; x += 0.0025)
            for (double z = -0.017; z < 0.0; z += 0.0025)
                for (double y = -0.003; y <= 0.003; y += 0.0025)
                    if (x * x + z * z < 0.017 * 0.017) s.add_particle({u::xyz(x, y, z) * u::metres, 1e-3 * u::metres, m});
        s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        s.set_time_step(5e-6 * u::seconds);
        s.run(20000);  // let the bed pick up the rotation
        auto ly = [&] {
            const auto& p = s.particles();
            double l = 0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                const Eigen::Vector3d x = p.column<field::position>()[i], v = p.column<field::velocity>()[i];
                l += p.column<field::mass>()[i] * x.cross(v)[1] +
                     p.column<field::angular_velocity>()[i][1] / p.column<field::inv_inertia>()[i];
            }
            return l;
        };
        auto rate = [&] {
            const auto& p = s.particles();
            double t = 0;
            for (std::size_t i = 0; i < p.size(); ++i)
                t += p.column<field::mass>()[i] * p.column<field::position>()[i].cross(Eigen::Vector3d(0, 0, -9.81))[1];
            for (auto w : walls) t -= s.wall_torque(w).y().value();
            return t;
        };
        const double l0 = ly();
        double integral = 0, r0 = rate();
        const int n = 4000;
        double scale = 0;
        for (int k = 0; k < n; ++k) {
            s.step();
            const double r1 = rate();
            integral += 0.5 * (r0 + r1) * s.time_step();
            scale += std::abs(r1) * s.time_step();
            r0 = r1;
        }
        CHECK(scale > 0);
        CHECK(std::abs((ly() - l0) - integral) < 2e-3 * scale);
        // and the drive does positive work against the bed
        double power = 0;
        for (auto w : walls) power += s.wall_power(w).value();
        CHECK(power > 0);
    }
}

TEST_CASE("walls: a sphere on top of a shaft (outer cylinder), and a moving plane throws a sphere at 2 v") {
    SUBCASE("outer cylinder carries the weight and the torque of an off-centre load") {
        scene<contact::hertz_mindlin<>> s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.2, .friction = 0.8});
        const auto shaft = s.add_wall(geometry::cylinder{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 1, 0), 0.01 * u::metres,
                                                         geometry::cylinder::side::outside},
                                      m);
        s.add_particle({u::xyz(0, 0.003, 0.01101) * u::metres, 1e-3 * u::metres, m});
        s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        s.set_time_step(5e-6 * u::seconds);
        s.run(60000);
        const double w = 2500 * 4.0 / 3.0 * M_PI * 1e-9 * 9.81;
        CHECK(s.wall_force(shaft).z().value() == doctest::Approx(-w).epsilon(1e-6).scale(0));
        CHECK(std::abs(s.wall_force(shaft).x().value()) < 1e-9 * w);
        // load at y = 3 mm on the top line: torque about the axis point r x F = (0, 0.003, 0.011) x (0, 0, -w)
        CHECK(s.wall_torque(shaft).x().value() == doctest::Approx(-0.003 * w).epsilon(1e-4).scale(0));
        CHECK(std::abs(s.wall_torque(shaft).y().value()) < 1e-6 * w * 0.01);
    }
    SUBCASE("translating plane") {
        // a wall of infinite mass moving at V towards a sphere at rest: an elastic, frictionless
        // contact sends the sphere off at 2 V (momentum and energy in the wall's frame)
        scene<contact::hertz, neighbour::brute_force> s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 1.0, .friction = 0.0});
        const double V = 0.3;
        geometry::rigid_motion push;
        push.velocity = u::xyz(V, 0, 0) * u::metres_per_second;
        const auto piston = s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(1, 0, 0)}, m, push, "piston");
        s.add_particle({u::xyz(0.0015, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.set_time_step(2e-6 * u::seconds);
        s.run(5000);
        const double vx = s.particles().column<field::velocity>()[0][0];
        CHECK(vx == doctest::Approx(2 * V).epsilon(1e-4).scale(0));
        CHECK(s.wall_force(piston).x().value() == doctest::Approx(0.0));  // contact over
    }
}

namespace {
/// The thread tests' scene: 600 polydisperse glass spheres falling onto a plane.
using threads_scene = scene<contact::hertz_mindlin<>, neighbour::verlet_list<>>;
void fill_threads_scene(threads_scene& s) {
    const auto m = s.add_material(glass);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    random_packing(s, m, 600, 0.02, 0.5e-3, 1.0e-3, 21, 0.0);
    s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m);
    s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
    s.set_time_step(5e-6 * u::seconds);
}
}  // namespace

TEST_CASE("threads: the threaded pair loop gives the serial result to round-off") {
    auto final_state = [](int threads) {
        threads_scene s;
        fill_threads_scene(s);
        run_on_threads(s, threads, 2000);
        return std::pair(in_id_order<field::position>(s), s.phase_seconds());
    };
    const auto [a, one] = final_state(1);
    const auto [b, two] = final_state(2);
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
    MESSAGE("largest position difference 1 vs 2 threads: " << worst << " m");
    CHECK(worst < 1e-9);
    // the balance accounting: no threaded pass on one thread; on two, the slowest thread's
    // working time fits inside the contact phase's wall time (its own clock), the mean below it
    CHECK(one.contact_busy_max == 0.0);
    CHECK(one.contact_balance() == 1.0);
    CHECK(two.contact_busy_max > 0.0);
    CHECK(two.contact_busy_max <= two.contacts);
    CHECK(two.contact_busy_mean <= two.contact_busy_max);
    CHECK(two.contact_busy_mean >= 0.5 * two.contact_busy_max);
    MESSAGE("contact pass balance on 2 threads: " << two.contact_balance());
}

TEST_CASE("threads: a measured balance moves the split, not the result") {
    // thread_balance::fixed repeats bit for bit on 2 threads; measured shares (timing-driven)
    // still give the serial result to round-off, and stay shares (sum 1, none below a tenth
    // of an equal share)
    auto final_state = [](int threads, thread_balance b) {
        threads_scene s;
        fill_threads_scene(s);
        s.set_thread_balance(b);
        CHECK(s.get_thread_balance() == b);
        run_on_threads(s, threads, 2000);
        return std::pair(in_id_order<field::position>(s), s.thread_shares());
    };
    const auto [serial, one] = final_state(1, thread_balance::measured);
    CHECK(one == std::vector<double>{1.0});
    const auto [f1, fixed_shares] = final_state(2, thread_balance::fixed);
    const auto [f2, fixed_again] = final_state(2, thread_balance::fixed);
    CHECK(fixed_shares == std::vector<double>{0.5, 0.5});
    bool same = f1.size() == f2.size();
    for (std::size_t i = 0; same && i < f1.size(); ++i) same = (f1[i] - f2[i]).norm() == 0.0;
    CHECK(same);
    const auto [measured, shares] = final_state(2, thread_balance::measured);
    REQUIRE(shares.size() == 2);
    CHECK(shares[0] + shares[1] == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::min(shares[0], shares[1]) >= 0.05);
    double worst = 0;
    for (std::size_t i = 0; i < serial.size(); ++i) worst = std::max(worst, (serial[i] - measured[i]).norm());
    MESSAGE("measured shares " << shares[0] << ", " << shares[1] << "; largest position difference from the serial run: " << worst << " m");
    CHECK(worst < 1e-9);
}

TEST_CASE("threads: run() in fused passes follows step() by step to round-off, on 2 and 3 threads") {
    // run() on threads computes the contacts and the next step's advance in fused passes, one
    // region for the steps between two list builds (scene::fused_steps: the surface rows
    // first, flags instead of barriers); step()
    // makes the advance, the list check and the contact pass one after the other (the
    // unfused path, its own implementation). The same physics: the same positions to
    // round-off, the same list builds. Three threads make a range that waits on two others.
    for (int threads : {2, 3}) {
        CAPTURE(threads);
        const std::size_t steps = threads == 2 ? 2000 : 400;
        threads_scene a, b;
        fill_threads_scene(a);
        fill_threads_scene(b);
        run_on_threads(a, threads, steps);
        on_threads(threads, [&] {
            for (std::size_t k = 0; k < steps; ++k) b.step();
        });
        const auto xa = in_id_order<field::position>(a), xb = in_id_order<field::position>(b);
        const auto va = in_id_order<field::velocity>(a), vb = in_id_order<field::velocity>(b);
        double dx = 0, dv = 0, vmax = 0;
        for (std::size_t i = 0; i < xa.size(); ++i) {
            dx = std::max(dx, (xa[i] - xb[i]).norm());
            dv = std::max(dv, (va[i] - vb[i]).norm());
            vmax = std::max(vmax, vb[i].norm());
        }
        MESSAGE(threads << " threads, run() against step(): largest position difference " << dx << " m, velocity " << dv
                        << " m/s (largest speed " << vmax << " m/s)");
        CHECK(dx < 1e-9);
        CHECK(dv < 1e-6 * std::max(vmax, 1e-3));
        CHECK(a.rebuilds() == b.rebuilds());
        CHECK(a.time() == doctest::Approx(b.time()).epsilon(1e-12));
    }
}

namespace {
bool mentions(const std::string& msg, std::initializer_list<const char*> words) {
    for (const char* w : words)
        if (msg.find(w) == std::string::npos) return false;
    return true;
}
}  // namespace

TEST_CASE("spatial sort: a contact whose particles change order keeps its friction and rolling history") {
    // Sphere B rolls off the top of sphere A, both resting on a floor, a third sphere far off
    // fixes the sort's grid. A and B share a grid cell until B crosses into the next one in x
    // while still on A: the sort after that puts B after A, so their contact's entry moves from
    // B's row to A's. The particles' labels are not physics: the run sorting at every build must
    // follow the run that never sorts to round-off, with the contact's tangential spring, rolling
    // moment and dashpot velocity turned to A's side (pair_list::remap, swap_sides).
    using rolling_scene = scene<contact::hertz_mindlin<contact::rolling::epsd>, neighbour::verlet_list<>>;
    const double r = 1e-3, skin = 0.05 * r, h = 2 * r + skin;  // the sort's cell: 2 r_max + skin
    struct track {
        std::vector<Eigen::Vector3d> b;
        bool flipped_in_contact = false;
    };
    auto run = [&](std::size_t sort_interval) {
        rolling_scene s;
        s.neighbour_search().set_skin(skin * u::metres);
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.5, .friction = 0.5, .rolling_friction = 0.1});
        const double xa = 4.9 * h, dx = -0.02 * r;
        const auto b = s.add_particle({u::xyz(xa + dx, 0, r + std::sqrt(4 * r * r - dx * dx) - 1e-7) * u::metres, r * u::metres, m,
                                       u::xyz(0.02, 0, 0) * u::metres_per_second});
        const auto a = s.add_particle({u::xyz(xa, 0, r) * u::metres, r * u::metres, m});
        s.add_particle({u::xyz(0, 0, r) * u::metres, r * u::metres, m});
        s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m);
        s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        s.set_sort_interval(sort_interval);
        s.set_time_step(0.2 * s.critical_time_step());
        track t;
        bool before = true, touching = true;
        for (int c = 0; c < 400; ++c) {
            s.run(100);
            const auto& x = s.particles().column<field::position>();
            const std::size_t ia = *s.index_of(a), ib = *s.index_of(b);
            const bool now = ib < ia, touch = (x[ia] - x[ib]).norm() < 2 * r;
            if (now != before && touch && touching) t.flipped_in_contact = true;
            before = now;
            touching = touch;
            t.b.push_back(x[ib].template cast<double>().eigen());
        }
        return t;
    };
    const auto still = run(0), sorted = run(1);
    CHECK(sorted.flipped_in_contact);
    CHECK_FALSE(still.flipped_in_contact);
    double worst = 0, travel = 0;
    for (std::size_t k = 0; k < still.b.size(); ++k) {
        worst = std::max(worst, (still.b[k] - sorted.b[k]).norm());
        travel = std::max(travel, (still.b[k] - still.b.front()).norm());
    }
    MESSAGE("B travelled " << travel << " m; largest difference sorted vs unsorted " << worst << " m");
    CHECK(travel > r);  // B left A
    CHECK(worst < 1e-9);
}

TEST_CASE("spatial sort: the particles follow the Z-order curve of their cells, on 1, 2 and 3 threads") {
    // The first list build sorts the particles along the Z-order (Morton) curve of cells
    // 2 r_max + skin wide from the lowest corner, ties by index; on threads each sorts a bucket
    // of the curve (scene::curve_order, a radix sort by code). Here the order is computed
    // independently: each cell coordinate's bits interleaved one at a time, x lowest, and
    // std::sort. 600 spheres in a 20 mm box: ten cells a side, codes of 12 bits (two radix
    // passes).
    auto morton = [](const std::array<std::uint64_t, 3>& c) {
        std::uint64_t code = 0;
        for (int bit = 0; bit < 21; ++bit)
            for (int d = 0; d < 3; ++d) code |= ((c[std::size_t(d)] >> bit) & 1u) << (3 * bit + d);
        return code;
    };
    for (int threads : {1, 2, 3}) {
        threads_scene s;
        fill_threads_scene(s);
        const auto x0 = s.particles().column<field::position>();
        const auto r0 = s.particles().column<field::radius>();
        const auto id0 = s.particles().column<field::id>();
        on_threads(threads, [&] { s.prepare(); });
        const double h = 2 * *std::max_element(r0.begin(), r0.end()) + s.neighbour_search().skin();  // a dry law: no range
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
        for (const auto& p : x0) lo = lo.cwiseMin(p.eigen());
        std::vector<std::pair<std::uint64_t, std::size_t>> key;
        for (std::size_t i = 0; i < x0.size(); ++i) {
            std::array<std::uint64_t, 3> c{};
            for (int d = 0; d < 3; ++d) c[std::size_t(d)] = std::uint64_t((x0[i][d] - lo[d]) / h);
            key.push_back({morton(c), i});
        }
        std::sort(key.begin(), key.end());
        const auto& id = s.particles().column<field::id>();
        REQUIRE(id.size() == key.size());
        std::size_t same = 0;
        for (std::size_t q = 0; q < id.size(); ++q) same += id[q] == id0[key[q].second];
        MESSAGE(threads << " threads: " << same << " of " << id.size() << " particles in the curve's place; codes of "
                        << std::bit_width(key.back().first) << " bits");
        CHECK(same == id.size());
    }
}

TEST_CASE("bad input: each rejected value is named with its accepted range") {
    using S = scene<contact::hertz_mindlin<>>;
    S s;
    const auto m = s.add_material(glass);
    CHECK(mentions(error_of([&] { s.add_particle({u::xyz(0, 0, 0) * u::metres, -1e-3 * u::metres, m}); }),
                   {"radius", "-0.001", "(0, inf)"}));
    CHECK(mentions(error_of([&] { s.add_particle({u::xyz(0, 0, 0) * u::metres, 0.0 * u::metres, m}); }),
                   {"radius", "= 0"}));
    CHECK(mentions(error_of([&] { s.add_material({0.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3}); }),
                   {"density", "= 0"}));
    CHECK(mentions(error_of([&] { s.add_material({1000.0 * u::kilograms_per_cubic_metre, -1.0 * u::pascals, 0.3}); }),
                   {"youngs_modulus", "-1"}));
    CHECK(mentions(error_of([&] { s.add_material({1000.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.5}); }),
                   {"poisson_ratio", "0.5", "(-1, 0.5)"}));
    CHECK(mentions(error_of([&] { s.add_material({1000.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, -1.2}); }),
                   {"poisson_ratio", "-1.2"}));
    CHECK(mentions(error_of([&] { s.set_default_interaction({.restitution = 1.5}); }), {"restitution", "1.5", "(0, 1]"}));
    CHECK(mentions(error_of([&] { s.set_default_interaction({.restitution = 0.0}); }), {"restitution", "= 0"}));
    CHECK(mentions(error_of([&] { s.set_default_interaction({.restitution = 0.5, .friction = -0.1}); }),
                   {"friction", "-0.1", "[0, inf)"}));
    CHECK(mentions(error_of([&] { s.set_time_step(0.0 * u::seconds); }), {"time_step", "= 0"}));
    CHECK(mentions(error_of([&] { s.set_time_step(-1e-6 * u::seconds); }), {"time_step", "-1e-06"}));
    CHECK(mentions(error_of([&] { s.add_particle({u::xyz(std::nan(""), 0, 0) * u::metres, 1e-3 * u::metres, m}); }),
                   {"position", "nan"}));
    CHECK(mentions(error_of([&] { s.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, material_id{7}}); }),
                   {"material", "7"}));
    CHECK(mentions(error_of([&] {
                       s.add_wall(geometry::cylinder{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 0), 0.1 * u::metres}, m);
                   }),
                   {"cylinder.axis"}));

    SUBCASE("a time step above the stability limit, unless explicitly allowed") {
        s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
        s.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.set_time_step(1e-3 * u::seconds);
        CHECK(mentions(error_of([&] { s.step(); }), {"time_step", "0.001", "stability limit", "hertz", "glass"}));
        s.set_time_step(1e-3 * u::seconds, time_step_check::allow_unstable);
        CHECK(error_of([&] { s.step(); }).empty());
        // the limit itself is the Rayleigh step pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
        const double g = 1e7 / 2.6;
        CHECK(s.critical_time_step().value() ==
              doctest::Approx(M_PI * 1e-3 * std::sqrt(2500 / g) / (0.1631 * 0.3 + 0.8766)).epsilon(1e-12).scale(0));
    }
    SUBCASE("missing interaction names both materials") {
        const auto steel = s.add_material({7800.0 * u::kilograms_per_cubic_metre, 2e11 * u::pascals, 0.3, "steel"});
        s.set_interaction(m, m, {.restitution = 0.5});
        s.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.add_wall(geometry::plane{u::xyz(0, 0, -0.1) * u::metres, u::xyz(0, 0, 1)}, steel);
        s.set_time_step(1e-6 * u::seconds);
        CHECK(mentions(error_of([&] { s.step(); }), {"glass", "steel", "set_interaction"}));
    }
    SUBCASE("linear law without a spring constant") {
        scene<contact::linear_spring_dashpot<>> l;
        const auto q = l.add_material(glass);
        l.set_default_interaction({.restitution = 0.5});
        l.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, q});
        l.set_time_step(1e-6 * u::seconds);
        CHECK(mentions(error_of([&] { l.step(); }), {"normal_stiffness"}));
    }
}

TEST_CASE("bad state: particles behind a wall, deep initial overlaps, NaN during a run") {
    using S = scene<contact::hertz_mindlin<>>;
    SUBCASE("behind a wall") {
        S s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.5});
        s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m, {}, "floor");
        s.add_particle({u::xyz(0, 0, 0.01) * u::metres, 1e-3 * u::metres, m});
        s.add_particle({u::xyz(0, 0, -0.01) * u::metres, 1e-3 * u::metres, m});
        s.set_time_step(1e-6 * u::seconds);
        CHECK(mentions(error_of([&] { s.step(); }), {"particle id 1", "floor", "-0.01"}));
    }
    SUBCASE("overlap beyond the threshold") {
        S s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.5});
        s.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.add_particle({u::xyz(0, 0, 1.8e-3) * u::metres, 1e-3 * u::metres, m});
        s.set_time_step(1e-6 * u::seconds);
        CHECK(mentions(error_of([&] { s.step(); }), {"id 0", "id 1", "overlap", "0.2"}));
        s.set_max_initial_overlap(0.25);
        CHECK(error_of([&] { s.step(); }).empty());
    }
    SUBCASE("NaN in the state during a run names the particle and the step") {
        S s;
        const auto m = s.add_material(glass);
        s.set_default_interaction({.restitution = 0.5});
        s.add_particle({u::xyz(0, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.add_particle({u::xyz(0.01, 0, 0) * u::metres, 1e-3 * u::metres, m});
        s.set_time_step(1e-6 * u::seconds);
        s.run(10);
        s.particles().column<field::velocity>()[1][2] = std::nan("");
        CHECK(mentions(error_of([&] { s.run(10); }), {"non-finite", "particle id 1", "step 1"}));
    }
}

TEST_CASE("parallel_max_blocks: the largest value of every block length, and NaN of either sign anywhere") {
    // the blocks' maxima by max_over; the answer from std::max_element
    auto blocks_of = [](const auto& values) {
        using T = typename std::decay_t<decltype(values)>::value_type;
        return [&values](std::size_t i0, std::size_t i1) { return max_over<T>(i0, i1, [&](std::size_t i) { return values[i]; }); };
    };
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (const std::size_t n : {std::size_t(1), std::size_t(127), std::size_t(128), std::size_t(129), std::size_t(1000)}) {
        std::vector<double> v(n);
        for (auto& x : v) x = u01(rng) * u01(rng) * 1e-6;
        v[n / 2] = n > 2 ? 0.0 : v[n / 2];
        for (const std::size_t block : {std::size_t(1), std::size_t(7), std::size_t(128)}) {
            CHECK(parallel_max_blocks<double>(n, block, blocks_of(v)) == *std::max_element(v.begin(), v.end()));
            auto w = v;
            w[n - 1] = std::numeric_limits<double>::infinity();
            CHECK(parallel_max_blocks<double>(n, block, blocks_of(w)) == std::numeric_limits<double>::infinity());
            for (const double nan : {std::nan(""), -std::nan("")}) {
                w = v;
                w[(n * 3) / 4] = nan;
                CHECK(std::isnan(parallel_max_blocks<double>(n, block, blocks_of(w))));
            }
        }
    }
    // float: the 32-bit pattern
    const std::vector<float> f = {1.5f, 3.25f, 0.0f, 2.0f};
    CHECK(parallel_max_blocks<float>(f.size(), 3, blocks_of(f)) == 3.25f);
}

TEST_CASE("thread_team: every thread once per pass, a barrier no thread passes early, nested passes, exceptions, waking sleepers") {
    thread_team team(3);
    REQUIRE(team.size() == 3);
    const auto caller = std::this_thread::get_id();
    // each id once, the caller's thread as id 0, k = 3
    std::vector<int> seen(3, 0);
    std::vector<unsigned> ks(3, 0);  // each thread writes its own slot (no race)
    bool caller_is_0 = false;
    team.run([&](unsigned id, unsigned k) {
        seen[id] += 1;
        ks[id] = k;
        if (id == 0) caller_is_0 = std::this_thread::get_id() == caller;
    });
    CHECK(seen == std::vector<int>{1, 1, 1});
    CHECK(caller_is_0);
    CHECK(ks == std::vector<unsigned>{3, 3, 3});
    // after the r-th barrier every thread has counted r + 1 times: 3 (r + 1) arrivals
    std::atomic<int> arrivals{0}, early{0};
    team.run([&](unsigned, unsigned k) {
        for (int r = 0; r < 200; ++r) {
            arrivals.fetch_add(1);
            team.barrier();
            if (arrivals.load() < int(k) * (r + 1)) early.fetch_add(1);
            team.barrier();  // nobody counts the next round before all have checked this one
        }
    });
    CHECK(arrivals.load() == 3 * 200);
    CHECK(early.load() == 0);
    // a pass inside a pass runs on its caller's thread alone
    std::atomic<int> inner{0}, inner_k_not_1{0};
    team.run([&](unsigned, unsigned) {
        team.run([&](unsigned id, unsigned k) {
            inner.fetch_add(1);
            if (k != 1 || id != 0) inner_k_not_1.fetch_add(1);
        });
    });
    CHECK(inner.load() == 3);
    CHECK(inner_k_not_1.load() == 0);
    // an exception on a worker reaches the caller; the team still works
    CHECK_THROWS_AS(team.run([](unsigned id, unsigned) {
        if (id == 2) throw std::runtime_error("thread 2");
    }), std::runtime_error);
    std::atomic<int> after{0};
    team.run([&](unsigned, unsigned) { after.fetch_add(1); });
    CHECK(after.load() == 3);
    // workers that went to sleep (no pass for longer than spin_before_sleep) wake for the next
    const auto keep = spin_before_sleep.load();
    spin_before_sleep = std::chrono::microseconds(500);
    team.run([](unsigned, unsigned) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    std::atomic<int> woken{0};
    team.run([&](unsigned, unsigned) { woken.fetch_add(1); });
    CHECK(woken.load() == 3);
    spin_before_sleep = keep;
}

TEST_CASE("parallel_for and parallel_max_blocks on three threads: every index once, the serial maximum") {
    const std::size_t keep = parallel_min_particles;
    parallel_min_particles = 0;
    set_threads(3);
    std::vector<int> hits(1001, 0);
    parallel_for(hits.size(), [&](std::size_t i) { hits[i] += 1; });
    CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<double> v(1001);
    for (auto& x : v) x = u01(rng);
    auto blocks = [&v](std::size_t i0, std::size_t i1) { return max_over<double>(i0, i1, [&](std::size_t i) { return v[i]; }); };
    CHECK(parallel_max_blocks<double>(v.size(), 16, blocks) == *std::max_element(v.begin(), v.end()));
    v[999] = std::nan("");
    CHECK(std::isnan(parallel_max_blocks<double>(v.size(), 16, blocks)));
    // unequal loop shares (thread_balance::measured publishes them): still every index once and
    // the serial maximum; the parts follow the shares; shares for another thread count are ignored
    v[999] = 0.5;
    set_loop_shares({0.2, 0.5, 0.3});
    CHECK(part_begin(1000, 1, 3) == 200);
    CHECK(part_begin(1000, 2, 3) == 700);
    CHECK(part_begin(1000, 3, 3) == 1000);
    CHECK(part_begin(1000, 1, 2) == 500);
    std::fill(hits.begin(), hits.end(), 0);
    parallel_for(hits.size(), [&](std::size_t i) { hits[i] += 1; });
    CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
    CHECK(parallel_max_blocks<double>(v.size(), 16, blocks) == *std::max_element(v.begin(), v.end()));
    clear_loop_shares();
    CHECK(part_begin(1000, 1, 3) == 333);
    parallel_min_particles = keep;
    set_threads(1);
}

/// The VmFlags of the mapping that holds address p, from the kernel's /proc/self/smaps ("" if
/// not found or not readable).
static std::string vm_flags_of(const void* p) {
    std::ifstream smaps("/proc/self/smaps");
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        unsigned long long lo = 0, hi = 0;
        if (std::sscanf(line.c_str(), "%llx-%llx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
            inside = a >= lo && a < hi;
        } else if (inside && line.rfind("VmFlags:", 0) == 0) {
            return line.substr(8) + " ";
        }
    }
    return "";
}

TEST_CASE("column_allocator: large columns start on a 2 MiB boundary, advised onto huge pages, and keep their values through growth") {
    using big_alloc = column_allocator<double>;
    column_vector<double> big;
    std::vector<double> reference;
    for (int i = 0; i < 100000; ++i) {  // 800 kB, through every reallocation of the growth
        big.push_back(std::sin(0.001 * i));
        reference.push_back(std::sin(0.001 * i));
    }
    REQUIRE(big_alloc::is_huge(big.capacity()));
    CHECK(reinterpret_cast<std::uintptr_t>(big.data()) % big_alloc::huge_page == 0);
    CHECK(std::equal(big.begin(), big.end(), reference.begin(), reference.end()));
    column_vector<double> small(100, 1.0);
    CHECK_FALSE(big_alloc::is_huge(small.capacity()));
    // particle columns are column_vectors: 20 000 positions are 480 kB
    particle_store<double, meta::type_list<field::position, field::radius>> store;
    store.resize(20000);
    CHECK(reinterpret_cast<std::uintptr_t>(store.data<field::position>()) % big_alloc::huge_page == 0);
#if defined(__linux__)
    // the kernel's own record of the advice: "hg" in the mapping's VmFlags
    const std::string flags = vm_flags_of(big.data());
    if (flags.empty()) {
        MESSAGE("/proc/self/smaps not readable: the huge-page advice is not checked");
    } else {
        CHECK(flags.find(" hg ") != std::string::npos);
        CHECK(vm_flags_of(store.data<field::position>()).find(" hg ") != std::string::npos);
    }
#endif
}

TEST_CASE("scene::reserve: adding the reserved particles moves no column") {
    scene<contact::hertz_mindlin<>> s;
    const auto m = s.add_material(glass);
    s.reserve(5000);
    const auto* x0 = s.particles().data<field::position>();
    const auto* w0 = s.particles().data<field::angular_velocity>();
    for (int i = 0; i < 5000; ++i)
        s.add_particle({u::xyz(0.003 * (i % 20), 0.003 * ((i / 20) % 20), 0.003 * (i / 400)) * u::metres, 1e-3 * u::metres, m});
    CHECK(s.size() == 5000);
    CHECK(s.particles().data<field::position>() == x0);
    CHECK(s.particles().data<field::angular_velocity>() == w0);
    s.add_particle({u::xyz(0.5, 0.5, 0.5) * u::metres, 1e-3 * u::metres, m});  // one more: the column grows
    CHECK(s.particles().column<field::position>().capacity() > 5000);
}

TEST_CASE("a dry scene stores only the columns its policies need") {
    using frictionless = scene<contact::hertz, neighbour::linked_cells>;
    using frictional = scene<contact::hertz_mindlin<>, neighbour::verlet_list<>>;
    static_assert(!frictionless::rotating);
    static_assert(!frictionless::store_type::has<field::angular_velocity>);
    static_assert(!frictionless::store_type::has<field::reference_position>);
    static_assert(frictional::rotating);
    static_assert(frictional::store_type::has<field::torque>);
    static_assert(frictional::store_type::has<field::reference_position>);
    using translating = scene<contact::hertz_mindlin<>, integrate::velocity_verlet<integrate::dof::translating>>;
    static_assert(!translating::rotating);
    CHECK(frictional::fields::size == frictionless::fields::size + 4);
}
