// Liquid transfer (paper sections 2-3): the exact Washburn step against the closed forms, the
// capacity curve, conservation of liquid and momentum in a pass, removal and growth keeping the
// lists consistent, a dry scene carrying nothing, and bad input named.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <wetdem/wetdem.hpp>

#include "errors.hpp"
#include "threads.hpp"

using namespace wetdem;
namespace u = wetdem::units;

namespace {
using wet = scene<contact::hertz_mindlin<>, transfer::paper_model<2>>;

/// A wet scene with gravel, water-particle and wall materials and the water/cement liquids.
struct wet_setup {
    wet s;
    material_id gravel, water;
    explicit wet_setup(transfer::parameters p = {}) {
        gravel = s.add_material({2650.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "gravel"});
        water = s.add_material({998.0 * u::kilograms_per_cubic_metre, 1e5 * u::pascals, 0.45, "water"});
        s.set_default_interaction({.restitution = 0.5, .friction = 0.3});
        s.set_liquids(liquid::water_cement_model());
        s.set_transfer(p);
        s.set_absorption(gravel, {1e-9 * u::square_metres, liquid::gravel_example(), 1e-3 * u::metres});
    }
    std::uint64_t grain(double x, double y, double z, double r = 1e-3) {
        return s.add_particle({u::xyz(x, y, z) * u::metres, r * u::metres, gravel});
    }
    std::uint64_t drop(double x, double y, double z, double r, Eigen::Vector3d v = Eigen::Vector3d::Zero()) {
        return s.add_liquid_particle(
            {u::xyz(x, y, z) * u::metres, r * u::metres, water, u::xyz(v[0], v[1], v[2]) * u::metres_per_second, {1.0, 0.0}});
    }
    Eigen::Vector3d momentum() const {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        const auto& m = s.particles().column<field::mass>();
        const auto& v = s.particles().column<field::velocity>();
        for (std::size_t i = 0; i < s.size(); ++i) p += double(m[i]) * v[i].eigen();
        return p;
    }
};
}  // namespace

TEST_CASE("transfer: a dry scene stores no moisture columns and holds no liquid machinery") {
    using dry = scene<contact::hertz_mindlin<>>;
    using dry_none = scene<contact::hertz_mindlin<>, transfer::none>;
    static_assert(std::is_same_v<dry::fields, dry_none::fields>);
    static_assert(!dry::store_type::has<field::liquid_volume> && !dry::wet);
    static_assert(std::is_empty_v<transfer::engine<transfer::none, double>>);
    static_assert(wet::store_type::has<field::liquid_volume> && wet::store_type::has<field::liquid<2>>);
    CHECK(sizeof(dry) == sizeof(dry_none));
}

TEST_CASE("transfer: the Washburn step matches the closed forms of eq. (1)") {
    // ds/dt = a/s - b: b = 0 gives s^2 = s0^2 + 2 a t; b > 0 gives
    // t = (s0 - s)/b + (a/b^2) ln((a - b s0)/(a - b s))  (MODELS.md)
    const double s0 = 5e-4, a = 1.456e-5, b = 9.79e-3, dt = 1e-4;
    double s = s0, worst = 0;
    for (int k = 1; k <= 20000; ++k) {
        s = transfer::advance_penetration(s, a, 0.0, dt);
        const double ex = std::sqrt(s0 * s0 + 2 * a * k * dt);
        worst = std::max(worst, std::abs(s - ex) / ex);
    }
    MESSAGE("no gravity: largest relative error over 20000 steps " << worst);
    CHECK(worst < 1e-12);
    s = s0;
    worst = 0;
    for (int k = 1; k <= 20000; ++k) {
        s = transfer::advance_penetration(s, a, b, dt);
        const double t = (s0 - s) / b + a / (b * b) * std::log((a - b * s0) / (a - b * s));
        worst = std::max(worst, std::abs(t - k * dt) / (k * dt));
        REQUIRE(s < a / b);  // never beyond the Jurin depth
    }
    MESSAGE("gravity: largest relative error of t(s) over 20000 steps " << worst);
    CHECK(worst < 1e-9);
    // one long step equals many short ones (the step is exact, not an approximation)
    const double one = transfer::advance_penetration(s0, a, b, 1.0);
    double many = s0;
    for (int k = 0; k < 1000; ++k) many = transfer::advance_penetration(many, a, b, 1e-3);
    CHECK(std::abs(one - many) / one < 1e-10);
}

TEST_CASE("transfer: the capacity curve interpolates the table and scales with the number of grains") {
    using namespace u;
    const liquid::capacity_curve c({{1e-3 * metres, 1e-10 * cubic_metres}, {3e-3 * metres, 5e-10 * cubic_metres}});
    CHECK(c.per_grain(2e-3) == doctest::Approx(3e-10).epsilon(1e-14).scale(0));
    CHECK(c.per_grain(0.5e-3) == doctest::Approx(1e-10).epsilon(1e-14).scale(0));  // flat beyond the ends
    CHECK(c.per_grain(9e-3) == doctest::Approx(5e-10).epsilon(1e-14).scale(0));
    // a particle of core radius 10 grains' radius stands for 1000 grains
    CHECK(c.of_particle(1e-2, 1e-3) == doctest::Approx(1000 * 1e-10).epsilon(1e-12).scale(0));
    // the documented gravel example: 2.6 % absorbed + a 0.05 mm film, at r = 4 mm
    const double r = 4e-3;
    CHECK(liquid::gravel_example().per_grain(r) ==
          doctest::Approx(0.026 * 4.0 / 3.0 * std::numbers::pi * r * r * r + 0.05e-3 * 4 * std::numbers::pi * r * r)
              .epsilon(1e-12)
              .scale(0));
}

TEST_CASE("transfer: liquid and momentum are conserved while a moving water particle wets a grain") {
    transfer::parameters p;
    p.adhesion_volume = 1e-11 * u::cubic_metres;
    p.exchange_fraction = 1.0 * u::si::hertz;
    wet_setup w(p);
    const auto g = w.grain(0, 0, 0);
    const auto d = w.drop(1.49e-3, 0, 0, 0.5e-3, Eigen::Vector3d(0.0, 0.02, 0.0));  // touching, sliding by
    w.s.set_time_step(0.2 * w.s.critical_time_step());
    w.s.run(1);
    const Eigen::Vector3d p0 = w.momentum();
    const auto added = w.s.liquid_added();
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
        w.s.run(50);
        worst = std::max(worst, (w.momentum() - p0).norm() / p0.norm());
        const auto tot = w.s.liquid_quanta_totals();
        REQUIRE(tot[0] == added[0]);
        REQUIRE(tot[1] == added[1]);
    }
    const auto gi = *w.s.index_of(g);
    const double taken = w.s.particles().column<field::liquid_volume>()[gi];
    MESSAGE("grain took " << taken << " m^3; largest relative momentum change " << worst);
    CHECK(taken >= 1e-11);  // at least the first-contact adhesion volume
    CHECK(w.s.moisture_state(gi) == liquid::state::moist);
    CHECK(worst < 1e-12);
    (void)d;
}

TEST_CASE("transfer: an emptied water particle is removed and the other contacts keep their history") {
    transfer::parameters p;
    p.adhesion_volume = 1e-9 * u::cubic_metres;  // more than the droplet: it empties at first contact
    wet_setup w(p);
    w.s.set_gravity(u::xyz(0.0, 0.0, -9.81) * u::metres_per_second_squared);
    w.s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, w.gravel);
    // a on the floor, b resting on a: a contact with a tangential history
    const auto a = w.grain(0, 0, 1e-3), b = w.grain(0, 0, 3e-3);
    w.s.set_time_step(0.2 * w.s.critical_time_step());
    w.s.run(4000);
    // a water particle just touching b from the side: it empties at its first contact
    const auto zb = double(w.s.particles().column<field::position>()[*w.s.index_of(b)][2]);
    const auto d = w.drop(1.449e-3, 0, zb, 0.45e-3);
    w.s.run(10);
    CHECK_FALSE(w.s.index_of(d).has_value());
    CHECK(w.s.size() == 2);
    const auto ia = *w.s.index_of(a), ib = *w.s.index_of(b);
    const double vd = 4.0 / 3.0 * std::numbers::pi * std::pow(0.45e-3, 3);
    CHECK(w.s.particles().column<field::liquid_volume>()[ib] == doctest::Approx(vd).epsilon(1e-12).scale(0));
    // the a-b contact is still listed as closed
    const auto& t = w.s.pairs().topo;
    bool found = false;
    for (std::size_t i = 0; i + 1 < t.row.size(); ++i)
        for (auto k = t.row[i]; k < t.row[i + 1]; ++k)
            if ((i == std::min(ia, ib)) && t.partner[k] == std::max(ia, ib)) found = w.s.pairs().closed[k] != 0;
    CHECK(found);
    const auto tot = w.s.liquid_quanta_totals();
    CHECK(tot[0] == w.s.liquid_added()[0]);
}

TEST_CASE("transfer: a grain that grows into a neighbour touches it without moving (growth in the lists)") {
    transfer::parameters p;
    p.adhesion_volume = 5e-10 * u::cubic_metres;
    wet_setup w(p);
    // two grains 0.03 mm apart at rest in zero gravity, a skin of 0.02 mm (the pair is not in
    // the list); a water particle (9.0e-10 m^3, it stays) touching the left one gives it the
    // 5e-10 m^3 adhesion volume at first contact: its film (radius + 0.038 mm) closes the gap,
    // which only the growth term of the rebuild criterion can notice
    const auto left = w.grain(0, 0, 0), right = w.grain(2.03e-3, 0, 0);
    w.drop(-1.599e-3, 0, 0, 0.6e-3);
    w.s.neighbour_search().set_skin(0.02e-3 * u::metres);
    w.s.set_time_step(0.2 * w.s.critical_time_step());
    w.s.run(2);
    const auto il = *w.s.index_of(left);
    CHECK(w.s.size() == 3);  // no removal (which would rebuild the lists anyway)
    const double target = std::cbrt(1e-9 + 3 * 5e-10 / (4 * std::numbers::pi));
    CHECK(double(w.s.particles().column<field::target_radius>()[il]) == doctest::Approx(target).epsilon(1e-4).scale(0));
    // the sphere follows the film at film_growth_speed (0.05 m/s): 0.038 mm in ~100 steps
    w.s.run(std::size_t(std::ceil((target - 1e-3) / (0.05 * w.s.time_step()))) + 10);
    CHECK(double(w.s.particles().column<field::radius>()[*w.s.index_of(left)]) ==
          doctest::Approx(target).epsilon(1e-4).scale(0));
    w.s.run(500);
    const auto ir = *w.s.index_of(right);
    MESSAGE("right grain pushed to " << w.s.particles().column<field::velocity>()[ir][0] << " m/s");
    CHECK(w.s.particles().column<field::velocity>()[ir][0] > 1e-3);  // the contact was found and pushed it
}

TEST_CASE("transfer: a film grows at film_growth_speed, and a grain wetted in contact does not launch its neighbour") {
    // Two 1 mm gravel grains touching at rest in zero gravity; a water particle touching the left
    // one gives it 5e-10 m^3 at first contact (film 0.038 mm). If the sphere jumped to its new
    // radius, the pair would overlap by 0.038 mm at once and the stored Hertz energy would push
    // them apart. Growing at speed v_g, the contact closes as if the grains approached at v_g: in
    // the frame of the growing surface (inertial while it grows steadily) the neighbour's speed is
    // at most v_g, so in the lab at most 2 v_g, damping only lowering it.
    auto run = [](double speed, double& v_right, double& grown_per_step, double& elastic) {
        transfer::parameters p;
        p.adhesion_volume = 5e-10 * u::cubic_metres;
        p.film_growth_speed = speed * u::metres_per_second;
        wet_setup w(p);
        const auto left = w.grain(0, 0, 0), right = w.grain(2.0e-3, 0, 0);
        w.drop(-1.6e-3 + 1e-7, 0, 0, 0.6e-3);
        w.s.set_time_step(0.2 * w.s.critical_time_step());
        const double dt = w.s.time_step();
        w.s.run(1);
        const auto& r = w.s.particles().column<field::radius>();
        const double r1 = double(r[*w.s.index_of(left)]);
        w.s.run(1);
        grown_per_step = (double(r[*w.s.index_of(left)]) - r1) / dt;
        // the Hertz energy a jump to the target radius stores in the grain-grain contact (the
        // water particle, 500 times softer, stores less than 1e-3 of it): (8/15) E* sqrt(R*) d^2.5
        const double d = double(w.s.particles().column<field::target_radius>()[*w.s.index_of(left)]) - 1e-3;
        const double e_star = 5e7 / (2 * (1 - 0.25 * 0.25));
        elastic = 8.0 / 15.0 * e_star * std::sqrt(0.5e-3) * std::pow(d, 2.5);
        v_right = 0;
        for (int k = 0; k < 400; ++k) {
            w.s.run(10);
            v_right = std::max(v_right, w.s.particles().column<field::velocity>()[*w.s.index_of(right)].norm());
        }
        CHECK(w.s.size() == 3);
    };
    const double vg = 0.05;
    double v_slow = 0, v_fast = 0, per_step = 0, per_step_fast = 0, e_el = 0, e_fast = 0;
    run(vg, v_slow, per_step, e_el);
    run(1e6, v_fast, per_step_fast, e_fast);
    MESSAGE("neighbour speed: growing at 0.05 m/s " << v_slow << " m/s, at once " << v_fast << " m/s; film "
                                                    << per_step << " m/s");
    CHECK(per_step == doctest::Approx(vg).epsilon(1e-6));  // dr/dt = v_g while below the target
    CHECK(v_slow > 0);                                      // it is pushed,
    CHECK(v_slow <= 2 * vg);                                // at most at twice the growth speed
    // at once: faster, bounded by the stored energy going into the right grain alone
    const double m = 2650 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
    CHECK(v_fast > 2 * vg);
    CHECK(v_fast <= std::sqrt(2 * e_fast / m));
}

TEST_CASE("transfer: bad input is an error that names the value") {
    using namespace u;
    CHECK(error_of([] { liquid::validate(liquid::absorption{-1e-9 * square_metres, liquid::gravel_example(), 1e-3 * metres}); })
              .find("permeability") != std::string::npos);
    auto bad_type = liquid::water_type();
    bad_type.viscosity = 0.0 * pascal_seconds;
    CHECK(error_of([&] { liquid::validate(bad_type); }).find("water.viscosity") != std::string::npos);
    bad_type = liquid::water_type();
    bad_type.surface_tension = -0.07 * newtons_per_metre;
    CHECK(error_of([&] { liquid::validate(bad_type); }).find("surface_tension") != std::string::npos);
    const auto sum = error_of([] { liquid::checked_fractions<2>({0.5, 0.4}, "composition"); });
    CHECK(sum.find("sum") != std::string::npos);
    CHECK(sum.find("0.9") != std::string::npos);
    CHECK(error_of([] {
              liquid::capacity_curve({{2e-3 * metres, 1e-10 * cubic_metres}, {1e-3 * metres, 2e-10 * cubic_metres}});
          }).find("must increase") != std::string::npos);
    CHECK(error_of([] {
              liquid::capacity_curve({{1e-3 * metres, std::numeric_limits<double>::quiet_NaN() * cubic_metres}});
          }).find("point 0 volume_per_grain") != std::string::npos);
    CHECK(error_of([] { liquid::capacity_curve({{1e-3 * metres, -1e-10 * cubic_metres}}); }).find("-1e-10") !=
          std::string::npos);
    transfer::parameters p;
    p.dissolve_fraction = 1.5;
    CHECK(error_of([&] { transfer::validate(p); }).find("dissolve_fraction") != std::string::npos);
    p.dissolve_fraction = 0.1;
    p.film_growth_speed = 0.0 * metres_per_second;
    CHECK(error_of([&] { transfer::validate(p); }).find("film_growth_speed") != std::string::npos);
    wet_setup w;
    transfer::injector<2> in;
    in.region_hi = xyz(1.0, 1.0, 1.0) * metres;
    in.flow_rate = flow_rate{-0.1 * litres_per_second};
    in.droplet_radius = 1e-3 * metres;
    in.composition = {1.0, 0.0};
    in.end = 1.0 * seconds;
    CHECK(error_of([&] { w.s.add_injector(in); }).find("injector.flow_rate") != std::string::npos);
    in.flow_rate = flow_rate{0.1 * litres_per_second};
    in.end = 0.0 * seconds;
    CHECK(error_of([&] { w.s.add_injector(in); }).find("injector.end") != std::string::npos);
    CHECK(error_of([&] {
              w.s.add_liquid_particle({xyz(0.0, 0.0, 0.0) * metres, 1e-3 * metres, w.water, {}, {0.7, 0.7}});
          }).find("sum") != std::string::npos);
    CHECK(error_of([&] { w.s.add_liquid_particle({xyz(0.0, 0.0, 0.0) * metres, -1e-3 * metres, w.water, {}, {1.0, 0.0}}); })
              .find("radius") != std::string::npos);
}

TEST_CASE("moisture state: a fine particle filled to its capacity in whole quanta is a suspension") {
    // the integer store fills a receiver to floor(capacity / quantum) quanta: that is full
    const double q = 1e-21, cap = 2.345678e-7, full = std::floor(cap / q) * q;
    CHECK(liquid::classify(1e-3, full, cap, 1e-5, 1e-4, 1.0, q) == liquid::state::suspension);
    CHECK(liquid::classify(1e-3, cap - 2 * q, cap, 1e-5, 1e-4, 1.0, q) == liquid::state::moist);
    CHECK(liquid::classify(1e-3, full, cap, 1e-3, 1e-4, 1.0, q) == liquid::state::moist);  // coarse grains never
    CHECK(liquid::classify(1e-3, 0.0, cap, 1e-5, 1e-4, 1.0, q) == liquid::state::dry);
    CHECK(liquid::classify(0.0, full, 0.0, 0.0, 1e-4, 1.0, q) == liquid::state::liquid);
}

TEST_CASE("injection: droplets inserted far from everything without a rebuild miss no contact") {
    // droplets rain on a bed of grains in a box; once with in-place insertion, once rebuilding on
    // every insertion. (1) Until the lists first differ the two runs are equal bit for bit;
    // (2) in the in-place run, after every step, every touching or bridge-range pair found by
    // brute force is in the pair list; (3) liquid is conserved to the quantum in both.
    auto make = [](bool rebuild) {
        auto w = std::make_unique<wet_setup>();
        auto& s = w->s;
        s.set_gravity(u::xyz(0.0, 0.0, -9.81) * u::metres_per_second_squared);
        s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, w->gravel);
        for (double x : {0.0, 0.01}) s.add_wall(geometry::plane{u::xyz(x, 0.0, 0.0) * u::metres, u::xyz(x == 0 ? 1.0 : -1.0, 0.0, 0.0)}, w->gravel);
        for (double y : {0.0, 0.01}) s.add_wall(geometry::plane{u::xyz(0.0, y, 0.0) * u::metres, u::xyz(0.0, y == 0 ? 1.0 : -1.0, 0.0)}, w->gravel);
        for (int k = 0; k < 16; ++k) w->grain(0.0015 + 0.0023 * (k % 4), 0.0015 + 0.0023 * (k / 4), 0.0012);
        transfer::injector<2> in;
        in.region_lo = u::xyz(0.002, 0.002, 0.012) * u::metres;
        in.region_hi = u::xyz(0.008, 0.008, 0.016) * u::metres;
        in.flow_rate = units::flow_rate{2e-6 * 1000.0 * u::litres_per_second};
        in.droplet_radius = 4e-4 * u::metres;
        in.material = w->water;
        in.composition = {1.0, 0.0};
        in.end = 0.02 * u::seconds;
        s.add_injector(in);
        s.set_rebuild_on_insertion(rebuild);
        s.set_time_step(2e-6 * u::seconds);
        return w;
    };
    auto a = make(false), b = make(true);
    a->s.run(1500);
    b->s.run(1500);
    REQUIRE(a->s.size() == b->s.size());
    CHECK(a->s.rebuild_causes().liquid_particles_in_place > 5);
    double differ = 0;  // matched by id (the runs sort at other rebuilds)
    for (std::size_t i = 0; i < a->s.size(); ++i) {
        const auto j = *b->s.index_of(a->s.particles().column<field::id>()[i]);
        differ = std::max(differ, (a->s.particles().column<field::position>()[i] - b->s.particles().column<field::position>()[j]).norm());
    }
    CHECK(differ == 0.0);
    std::size_t missed = 0, checked = 0;
    for (int k = 0; k < 13500; ++k) {
        a->s.run(1);
        const auto& p = a->s.particles();
        const auto& x = p.column<field::position>();
        const auto& r = p.column<field::radius>();
        const auto& t = a->s.pairs().topo;
        for (std::size_t i = 0; i < a->s.size(); ++i)
            for (std::size_t j = i + 1; j < a->s.size(); ++j) {
                if ((x[i] - x[j]).norm() - double(r[i] + r[j]) > 0) continue;
                ++checked;
                bool listed = false;
                for (auto q = t.row[i]; q < t.row[i + 1]; ++q) listed = listed || t.partner[q] == j;
                missed += !listed;
            }
    }
    b->s.run(13500);
    MESSAGE(a->s.size() << " particles; droplets inserted in place " << a->s.rebuild_causes().liquid_particles_in_place
                        << " times (rebuilds " << a->s.rebuilds() << " vs " << b->s.rebuilds() << " rebuilding on every insertion); "
                        << checked << " touching pairs checked, " << missed << " not listed");
    CHECK(checked > 1000);
    CHECK(missed == 0);
    CHECK(a->s.rebuilds() < b->s.rebuilds());
    CHECK(a->s.liquid_quanta_totals() == a->s.liquid_added());
    CHECK(b->s.liquid_quanta_totals() == b->s.liquid_added());
}

// ---------------------------------------------------------------- liquid bridges (eq. 3)
namespace {
using bridged = scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::liquid_bridges>;

/// Mikami et al. (1998) for equal spheres of radius R, written here from ../shared/MODELS.md:
/// F = pi R gamma F*, F* = exp(A h* + B) + C, A = -1.1 V*^-0.53,
/// B = (-0.34 L - 0.96) theta^2 - 0.019 L + 0.48, C = 0.0042 L + 0.078, L = log10 V*.
double mikami_equal(double R, double gap, double V, double gamma, double theta) {
    const double hs = gap / R, vs = V / (R * R * R), L = std::log10(vs);
    const double A = -1.1 * std::pow(vs, -0.53), B = (-0.34 * L - 0.96) * theta * theta - 0.019 * L + 0.48,
                 C = 0.0042 * L + 0.078;
    return std::numbers::pi * R * gamma * (std::exp(A * hs + B) + C);
}

struct bridge_setup {
    bridged s;
    material_id gravel;
    bridge_setup() {
        gravel = s.add_material({2650.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "gravel"});
        s.set_default_interaction({.restitution = 0.5, .friction = 0.3});
        s.set_liquids(liquid::water_cement_model());
        s.set_absorption(gravel, {1e-9 * u::square_metres, liquid::gravel_example(), 1e-3 * u::metres});
    }
    std::uint64_t moist(double x, double z, double vx, double vz, double liquid) {
        return s.add_particle({u::xyz(x, 0.0, z) * u::metres, 1e-3 * u::metres, gravel,
                               u::xyz(vx, 0.0, vz) * u::metres_per_second},
                              {liquid * u::cubic_metres, {1.0, 0.0}, 1e-3 * u::metres});
    }
};
}  // namespace

TEST_CASE("bridges: two moist grains pulled apart feel Mikami's force until the Lian rupture distance") {
    bridge_setup b;
    const double L = 1e-10;  // on each grain; the bridge holds 0.5 (L + L) = L
    const auto i = b.moist(0, 0, -0.5, 0, L), j = b.moist(2.0002e-3, 0, 0.5, 0, L);  // touching, separating fast
    b.s.set_time_step(2e-7 * u::seconds);
    b.s.run(1);
    const double R0 = double(b.s.particles().column<field::radius>()[0]);
    const double gamma = 0.0728, Sc = std::cbrt(L);  // theta = 0: (1 + theta/2) V^(1/3)
    double worst = 0, last_gap = 0;
    int samples = 0;
    bool ruptured = false;
    for (int k = 0; k < 4000 && !ruptured; ++k) {
        b.s.run(10);
        const auto& p = b.s.particles();
        const auto ii = *b.s.index_of(i), jj = *b.s.index_of(j);
        const double gap = (p.column<field::position>()[jj] - p.column<field::position>()[ii]).norm() - 2 * R0;
        const double f = p.column<field::force>()[ii][0];  // towards j (+x) when attractive
        if (gap > 0 && gap < 0.98 * Sc) {
            const double expect = mikami_equal(R0, gap, L, gamma, 0.0);
            worst = std::max(worst, std::abs(f - expect) / expect);
            ++samples;
        }
        if (gap > 1.02 * Sc) {
            ruptured = true;
            CHECK(f == 0.0);
            CHECK(b.s.bridge_count() == 0);
        }
        last_gap = gap;
    }
    MESSAGE("bridge force vs Mikami over " << samples << " samples: max relative difference " << worst
                                           << "; rupture expected at " << Sc << " m, last gap " << last_gap);
    CHECK(samples > 10);
    CHECK(worst < 1e-6);
    CHECK(ruptured);
}

TEST_CASE("bridges: a bridge keeps the liquid it took when it formed and gives it back when it ruptures") {
    // i and j part; k hits j while the i-j bridge stands. The i-j bridge keeps V = 0.5 (L + L)
    // (Mikami's force at every gap); j's share (0.5 L) is lent to it, so the new bridge holds
    // k's 0.5 L only.
    bridge_setup b;
    const double L = 1e-10;
    const auto i = b.moist(0, 0, -1.0, 0, L), j = b.moist(2.0002e-3, 0, 0.5, 0, L);
    b.s.set_time_step(2e-7 * u::seconds);
    b.s.run(1);
    const double R0 = double(b.s.particles().column<field::radius>()[0]);
    const auto k = b.moist(2.0002e-3 + 2 * R0 + 1e-4, 0, -1.0, 0, L);
    b.s.run(1);
    const double gamma = 0.0728;
    auto volume = [&](std::uint64_t id) { return double(b.s.particles().column<field::liquid_volume>()[*b.s.index_of(id)]); };
    const double Li = volume(i), Lj = volume(j), Lk = volume(k), total = Li + Lj + Lk;
    double worst_ij = 0, worst_jk = 0;
    int samples_ij = 0, samples_jk = 0;
    bool both = false, lent_right = false;
    for (int step = 0; step < 4000; ++step) {
        b.s.run(10);
        const auto& p = b.s.particles();
        const auto ii = *b.s.index_of(i), jj = *b.s.index_of(j), kk = *b.s.index_of(k);
        const auto& x = p.column<field::position>();
        const double gij = (x[jj] - x[ii]).norm() - 2 * R0, gjk = (x[kk] - x[jj]).norm() - 2 * R0;
        if (b.s.bridge_count() == 2) {
            both = true;
            lent_right = b.s.liquid_in_bridges(ii) == 0.5 * Li && b.s.liquid_in_bridges(jj) == 0.5 * Lj &&
                         b.s.liquid_in_bridges(kk) == 0.5 * Lk;
            // i's only force is the i-j bridge; k's only force the j-k bridge (once they parted)
            if (gij > 0 && gij < 0.98 * std::cbrt(L)) {
                const double expect = mikami_equal(R0, gij, 0.5 * (Li + Lj), gamma, 0.0);
                worst_ij = std::max(worst_ij, std::abs(double(p.column<field::force>()[ii][0]) - expect) / expect);
                ++samples_ij;
            }
            if (gjk > 0 && gjk < 0.98 * std::cbrt(0.5 * L)) {
                const double expect = mikami_equal(R0, gjk, 0.5 * Lk, gamma, 0.0);
                worst_jk = std::max(worst_jk, std::abs(double(-p.column<field::force>()[kk][0]) - expect) / expect);
                ++samples_jk;
            }
        }
        if (both && b.s.bridge_count() == 0) break;
    }
    MESSAGE("i-j bridge vs Mikami with the volume it formed with, while j holds a second bridge: " << samples_ij
            << " samples, max relative difference " << worst_ij << "; j-k bridge: " << samples_jk << " samples, " << worst_jk);
    CHECK(both);
    CHECK(lent_right);
    CHECK(samples_ij > 10);
    CHECK(samples_jk > 10);
    CHECK(worst_ij < 1e-6);
    CHECK(worst_jk < 1e-6);
    // all ruptured: nothing lent, every film as it was
    CHECK(b.s.bridge_count() == 0);
    CHECK(b.s.liquid_in_bridges() == 0.0);
    CHECK(volume(i) == Li);
    CHECK(volume(j) == Lj);
    CHECK(volume(k) == Lk);
    CHECK(volume(i) + volume(j) + volume(k) == total);
}

TEST_CASE("bridges: transfer cannot take the liquid a grain has lent to its bridges") {
    // moist i bridged to moist j and to dry k; the bridges hold 0.9 of each moist film, so of
    // the liquid the shear exchange (eq. 2) would move to k to equalise them, k can get only the
    // unlent tenth of i's film and of j's (j feeds i as i dries).
    bridge_setup b;
    b.s.set_bridges({.bridge_share = 0.9});
    {
        transfer::parameters t;
        t.exchange_fraction = 1.0 * u::si::hertz;
        b.s.set_transfer(t);
    }
    const double L = 1e-10;
    const auto i = b.moist(0, 0, 0, 0, L);
    b.s.set_time_step(2e-7 * u::seconds);
    b.s.run(1);
    const double R0 = double(b.s.particles().column<field::radius>()[0]);
    const auto j = b.moist(2 * R0 - 1e-7, 0, 0, 0, L);
    const auto k = b.moist(-(R0 + 1e-3 - 1e-7), 0, 0, 0, 0.0);
    b.s.run(1);
    auto column = [&](std::uint64_t id) { return double(b.s.particles().column<field::liquid_volume>()[*b.s.index_of(id)]); };
    const double Li = column(i), Lj = column(j), total = Li + Lj + column(k);
    double least_spare = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 2000; ++step) {
        // k is driven to spin in place: the shear of eq. (2) moves liquid from i to it
        b.s.particles().column<field::angular_velocity>()[*b.s.index_of(k)] = vec3<double>(0.0, 0.0, 300.0);
        b.s.run(10);
        for (auto id : {i, j}) least_spare = std::min(least_spare, column(id) - b.s.liquid_in_bridges(*b.s.index_of(id)));
    }
    const double held = b.s.liquid_in_bridges(*b.s.index_of(i));
    MESSAGE("i: film " << Li << " -> " << column(i) << " m^3, lent to its bridges " << held << ", k got " << column(k)
                       << "; least unlent film " << least_spare);
    CHECK(b.s.bridge_count() == 2);
    CHECK(held == doctest::Approx(0.9 * Li).epsilon(1e-12));
    CHECK(least_spare >= 0);
    CHECK(column(k) > 0);                                      // transfer ran
    // and took no lent liquid: at most the unlent tenth of i's film and of j's (which feeds i)
    CHECK(column(k) <= 0.1 * (Li + Lj) * (1 + 1e-12));
    CHECK(column(i) + column(j) + column(k) == doctest::Approx(total).epsilon(1e-14));
    CHECK(b.s.liquid_quanta_totals() == b.s.liquid_added());
}

TEST_CASE("bridges: no bridge before the first contact (hysteresis)") {
    bridge_setup b;
    const double L = 1e-10;
    // 0.1 mm apart (inside the rupture distance 0.46 mm), approaching slowly
    const auto i = b.moist(0, 0, 0.002, 0, L), j = b.moist(2.1e-3 + 2e-6, 0, -0.002, 0, L);
    b.s.set_time_step(2e-7 * u::seconds);
    b.s.run(1);
    CHECK(b.s.bridge_count() == 0);
    CHECK(b.s.particles().column<field::force>()[*b.s.index_of(i)][0] == 0.0);
    b.s.run(150000);  // they meet after ~0.025 s
    CHECK(b.s.bridge_count() == 1);
    (void)j;
}

TEST_CASE("bridges: a moist grain lifted off a wall feels the sphere-plane bridge and the wall the reaction") {
    bridge_setup b;
    const double L = 1e-10;
    const auto floor = b.s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, b.gravel);
    const auto i = b.moist(0, 0, 0.01, 0, L);
    // start just touching the floor, moving up
    b.s.particles();
    b.s.set_time_step(2e-7 * u::seconds);
    {
        auto& p = b.s.particles();
        p.column<field::position>()[0][2] = p.column<field::radius>()[0] * (1 - 1e-5);
        p.column<field::velocity>()[0] = vec3<double>(0.0, 0.0, 0.5);
    }
    b.s.run(1);
    const double R1 = double(b.s.particles().column<field::radius>()[0]);
    double worst = 0;
    int samples = 0;
    for (int k = 0; k < 1000; ++k) {
        b.s.run(10);
        const auto& p = b.s.particles();
        const double gap = p.column<field::position>()[0][2] - R1;
        const double V = 0.5 * L;  // the grain's share, one bridge
        if (gap <= 0 || gap > 0.9 * std::cbrt(V)) continue;
        // wall: r_harm = R1, R = 2 R1: F = 2 pi R1 gamma F*(gap / 2R1, V / (2R1)^3) = Mikami's
        // equal-sphere formula with R = 2 R1
        const double expect = mikami_equal(2 * R1, gap, V, 0.0728, 0.0);
        worst = std::max(worst, std::abs(-p.column<field::force>()[0][2] - expect) / expect);
        worst = std::max(worst, std::abs(b.s.wall_force(floor).si()[2] - expect) / expect);
        ++samples;
    }
    MESSAGE("wall bridge vs Mikami (R = 2 R1) over " << samples << " samples: " << worst);
    CHECK(samples > 10);
    CHECK(worst < 1e-6);
    (void)i;
}

TEST_CASE("bridges: a moist grain lifted off a mesh wall feels the same bridge as off the plane, once") {
    // a tilted square of two triangles; the grain leaves it over their shared diagonal edge,
    // where both faces and the edge are nearest: one bridge, Mikami's sphere-plane force
    bridge_setup b;
    const double L = 1e-10, R = 1e-3;
    const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitX()).normalized(), e2 = n.cross(e1);
    std::vector<Eigen::Vector3d> v{-5e-3 * e1 - 5e-3 * e2, 5e-3 * e1 - 5e-3 * e2, 5e-3 * e1 + 5e-3 * e2,
                                   -5e-3 * e1 + 5e-3 * e2};
    std::vector<std::array<std::uint32_t, 3>> t{{0, 1, 2}, {0, 2, 3}};
    if ((v[1] - v[0]).cross(v[2] - v[0]).dot(n) < 0) t = {{0, 2, 1}, {0, 3, 2}};
    const auto floor = b.s.add_wall(geometry::triangle_mesh::from_indexed(v, t, "tilted square"), b.gravel);
    const Eigen::Vector3d x0 = R * (1 - 1e-5) * n, v0 = 0.5 * n;
    b.s.add_particle({u::xyz(x0[0], x0[1], x0[2]) * u::metres, R * u::metres, b.gravel,
                      u::xyz(v0[0], v0[1], v0[2]) * u::metres_per_second},
                     {L * u::cubic_metres, {1.0, 0.0}, 1e-3 * u::metres});
    b.s.set_time_step(2e-7 * u::seconds);
    b.s.run(1);
    const double R1 = double(b.s.particles().column<field::radius>()[0]);
    double worst = 0, worst_wall = 0;
    int samples = 0;
    bool ruptured = false;
    for (int k = 0; k < 1000; ++k) {
        b.s.run(10);
        const auto& p = b.s.particles();
        const Eigen::Vector3d x = p.column<field::position>()[0].eigen(), f = p.column<field::force>()[0].eigen();
        const double gap = x.dot(n) - R1, V = 0.5 * L;
        if (gap > 1.02 * std::cbrt(V)) {
            ruptured = true;
            CHECK(f.norm() == 0.0);
            CHECK(b.s.bridge_count() == 0);
            break;
        }
        if (gap <= 0 || gap > 0.9 * std::cbrt(V)) continue;
        const double expect = mikami_equal(2 * R1, gap, V, 0.0728, 0.0);
        worst = std::max(worst, (f + expect * n).norm() / expect);  // towards the wall, along n
        worst_wall = std::max(worst_wall, (b.s.wall_force(floor).si() - expect * n).norm() / expect);
        ++samples;
    }
    MESSAGE("mesh bridge vs Mikami (R = 2 R1) over " << samples << " samples: particle " << worst << ", wall " << worst_wall);
    CHECK(samples > 10);
    CHECK(worst < 1e-6);
    CHECK(worst_wall < 1e-6);
    CHECK(ruptured);
}

// ---------------------------------------------------------------- suspension (eq. 4)
/// A suspension scene for cement grains (core 0.5 mm) in films of cement paste at capacity, with
/// no dry friction (the tangential force is the Bingham law's only), m = 0.5 s, h_min = 10 um.
struct paste_setup {
    scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::bridges_and_suspension> s;
    material_id cement = s.add_material({3150.0 * u::kilograms_per_cubic_metre, 5e6 * u::pascals, 0.3, "cement"});
    static constexpr double rc = 0.5e-3;
    double cap = liquid::cement_example().of_particle(rc, 1e-5);
    double ro = std::cbrt(rc * rc * rc + 3 * cap / (4 * std::numbers::pi));  ///< core + film
    transfer::initial_liquid<2> paste{cap * u::cubic_metres, {0.6, 0.4}, 1e-5 * u::metres};
    paste_setup() {
        s.set_default_interaction({.restitution = 0.5, .friction = 0.0});
        s.set_liquids(liquid::water_cement_model());
        s.set_absorption(cement, {1e-13 * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
        s.set_suspension({.regularisation = 0.5 * u::seconds, .min_layer = 1e-5 * u::metres});
    }
};

/// The velocity and spin of particle i that the last force pass saw (velocity Verlet:
/// v = v_half + dt/2 f/m, the spin likewise).
template <class Scene>
Eigen::Vector3d velocity_seen(const Scene& s, std::size_t i) {
    const auto& p = s.particles();
    return (p.template column<field::velocity>()[i].eigen() -
            0.5 * s.time_step() * p.template column<field::force>()[i].eigen() / double(p.template column<field::mass>()[i])).eval();
}
template <class Scene>
Eigen::Vector3d spin_seen(const Scene& s, std::size_t i) {
    const auto& p = s.particles();
    return (p.template column<field::angular_velocity>()[i].eigen() -
            0.5 * s.time_step() * p.template column<field::torque>()[i].eigen() *
                double(p.template column<field::inv_inertia>()[i]))
        .eval();
}
/// Particles 0 and 1 as the last force pass saw them: unit normal from 0 to 1, outer radii,
/// centre distance, and the velocity of 0's contact point relative to 1's.
struct pair_seen {
    Eigen::Vector3d n, vrel;
    double r0, r1, dist;
};
template <class Scene>
pair_seen pair_as_seen(const Scene& s) {
    const auto& p = s.particles();
    const Eigen::Vector3d xi = p.template column<field::position>()[0].eigen(), xj = p.template column<field::position>()[1].eigen();
    pair_seen q;
    q.r0 = p.template column<field::radius>()[0];
    q.r1 = p.template column<field::radius>()[1];
    q.dist = (xj - xi).norm();
    q.n = (xj - xi) / q.dist;
    q.vrel = velocity_seen(s, 0) - velocity_seen(s, 1) + spin_seen(s, 0).cross(q.r0 * q.n) + spin_seen(s, 1).cross(q.r1 * q.n);
    return q;
}

/// The paste of paste_setup (liquid::cement_paste_type): tau0 20 Pa, mu_p 0.1 Pa s, with the
/// Papanastasiou regularisation m = 0.5 s: tau(gammadot) in Pa.
double paste_stress(double gammadot) { return 20.0 * (1 - std::exp(-0.5 * gammadot)) + 0.1 * gammadot; }
/// Eq. (4) written out for a pair of paste_setup particles as the force pass saw them, on their
/// first step (k = 1): h = films - overlap (at least 1e-5 m), gammadot = speed / h,
/// r = 2 r0 r1 / (r0 + r1), phi = cores / outer spheres, F = 4 pi r^2 tau / (phi k).
struct paste_layer {
    double h, gammadot, force;
};
paste_layer paste_pair_layer(const pair_seen& q, double rc, double speed) {
    paste_layer out;
    out.h = std::max(1e-5, (q.r0 - rc) + (q.r1 - rc) - (q.r0 + q.r1 - q.dist));
    out.gammadot = speed / out.h;
    const double phi = (2 * rc * rc * rc) / (q.r0 * q.r0 * q.r0 + q.r1 * q.r1 * q.r1), k = 1;
    const double r = 2 * q.r0 * q.r1 / (q.r0 + q.r1);
    out.force = 4 * std::numbers::pi * r * r * paste_stress(out.gammadot) / (phi * k);
    return out;
}

TEST_CASE("threads: the threaded bridge and suspension pass gives the serial result to round-off") {
    // a touching lattice of planes of moist grains (just below their capacity: bridges) and of
    // paste particles (at capacity: suspensions), random velocities, serial and on 2 threads; on
    // a plane floor and on a mesh floor (their wall bridges and layers run on the threads too)
    struct outcome {
        std::vector<vec3<double>> x, v;
        std::size_t bridges = 0, suspension_pairs = 0;
        Eigen::Vector3d floor_force;
    };
    for (const bool mesh : {false, true}) {
    CAPTURE(mesh);
    auto final_state = [mesh](int threads) {
        paste_setup b;
        auto& s = b.s;
        const transfer::initial_liquid<2> moist{0.999 * b.cap * u::cubic_metres, {1.0, 0.0}, 1e-5 * u::metres};
        std::uint32_t seed = 7;
        auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0 - 0.5; };
        const double a = 1.999 * b.ro;  // outer spheres just touching: bridges and suspension pairs at once
        for (int i = 0; i < 7; ++i)
            for (int j = 0; j < 7; ++j)
                for (int k = 0; k < 7; ++k) {
                    const auto v = u::xyz(0.1 * rnd(), 0.1 * rnd(), 0.1 * rnd()) * u::metres_per_second;
                    s.add_particle({u::xyz(i * a, j * a, b.ro + k * a) * u::metres, b.rc * u::metres, b.cement, v},
                                   i % 2 == 0 ? b.paste : moist);
                }
        const std::vector<Eigen::Vector3d> sq{{-0.02, -0.02, 0}, {0.03, -0.02, 0}, {0.03, 0.03, 0}, {-0.02, 0.03, 0}};
        const std::vector<std::array<std::uint32_t, 3>> tri{{0, 1, 2}, {0, 2, 3}};
        const auto floor = mesh ? s.add_wall(geometry::triangle_mesh::from_indexed(sq, tri, "floor"), b.cement)
                                : s.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, b.cement);
        s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        s.set_time_step(0.5 * s.critical_time_step());
        run_on_threads(s, threads, 1500);
        outcome o;
        o.floor_force = s.wall_force(floor).si();
        for (const auto& p : in_id_order<field::position>(s)) o.x.push_back(p.template cast<double>());
        for (const auto& p : in_id_order<field::velocity>(s)) o.v.push_back(p.template cast<double>());
        o.bridges = s.bridge_count();
        o.suspension_pairs = s.suspension_contact_count();
        return o;
    };
    const auto one = final_state(1);
    const auto two = final_state(2);
    double worst = 0, worst_v = 0, vmax = 0;
    for (std::size_t i = 0; i < one.x.size(); ++i) {
        worst = std::max(worst, (one.x[i] - two.x[i]).norm());
        worst_v = std::max(worst_v, (one.v[i] - two.v[i]).norm());
        vmax = std::max(vmax, one.v[i].norm());
    }
    MESSAGE("1 vs 2 threads: largest position difference " << worst << " m, velocity " << worst_v << " m/s (of "
                                                          << vmax << "); " << one.bridges << " bridges, "
                                                          << one.suspension_pairs << " suspension pairs");
    CHECK(one.bridges > 50);  // the pass had work of both kinds
    CHECK(one.suspension_pairs > 20);
    CHECK(two.bridges == one.bridges);
    CHECK(two.suspension_pairs == one.suspension_pairs);
    CHECK(worst < 1e-9);
    CHECK(worst_v < 1e-12 * vmax);  // round-off (dropping the deferred shares gives 7e-3 of vmax)
    CHECK((one.floor_force - two.floor_force).norm() < 1e-9 * one.floor_force.norm());
    CHECK(one.floor_force.norm() > 0);
    }
}

TEST_CASE("suspension: two suspension particles sliding past each other feel the Bingham force of eq. (4)") {
    paste_setup b;
    auto& s = b.s;
    const auto cement = b.cement;
    const double rc = b.rc, ro = b.ro;
    const auto paste = b.paste;
    s.add_particle({u::xyz(0.0, 0.0, 0.0) * u::metres, rc * u::metres, cement, u::xyz(0.0, 0.01, 0.0) * u::metres_per_second}, paste);
    s.add_particle({u::xyz(2 * ro - 0.02e-3, 0.0, 0.0) * u::metres, rc * u::metres, cement}, paste);
    s.set_time_step(0.5 * s.critical_time_step());
    s.step();
    REQUIRE(s.moisture_state(0) == liquid::state::suspension);
    REQUIRE(s.suspension_contact_count() == 1);
    const auto& p = s.particles();
    const pair_seen q = pair_as_seen(s);
    const Eigen::Vector3d n = q.n, vt = q.vrel - q.vrel.dot(n) * n;
    // eq. (4) from its parts, on the tangential slip
    const paste_layer eq4 = paste_pair_layer(q, rc, vt.norm());
    const double g = eq4.gammadot, expect = eq4.force;
    const Eigen::Vector3d f0 = p.column<field::force>()[0].eigen();
    const Eigen::Vector3d ft = f0 - f0.dot(n) * n;
    MESSAGE("gammadot " << g << " 1/s, tangential force " << ft.norm() << " N, eq. (4) " << expect << " N");
    CHECK(ft.norm() == doctest::Approx(expect).epsilon(1e-9).scale(0));
    CHECK(ft.dot(vt) < 0);  // it opposes the sliding
    // the time-step limit names the suspension contacts when they are the stiffest
    CHECK(s.critical_time_step().value() > 0);
}

TEST_CASE("suspension, film_contact layer: a film-film contact carries eq. (4) on the whole relative velocity, no elastic force") {
    // Figure 6: two suspension particles whose films overlap and whose cores do not. With
    // film_contact::layer the dry law sees the cores only, so the film-film contact's force is
    // eq. (4) alone, with gammadot = |v_rel| / h and the force opposing v_rel (shear and squeeze)
    for (const bool cores_touch : {false, true}) {
        CAPTURE(cores_touch);
        paste_setup b;
        auto& s = b.s;
        s.set_default_interaction({.restitution = 1.0, .friction = 0.0});  // no damping: Hertz alone
        s.set_suspension({.regularisation = 0.5 * u::seconds, .min_layer = 1e-5 * u::metres,
                          .films = wet_contact::film_contact::layer});
        const double rc = b.rc, ro = b.ro;
        // film-film: the outer spheres overlap by 0.02 mm; core-core: the cores by 2 um
        const double dist0 = cores_touch ? 2 * rc - 2e-6 : 2 * ro - 0.02e-3;
        s.add_particle({u::xyz(0.0, 0.0, 0.0) * u::metres, rc * u::metres, b.cement,
                        u::xyz(0.004, 0.01, 0.0) * u::metres_per_second},
                       b.paste);  // approaching and sliding
        s.add_particle({u::xyz(dist0, 0.0, 0.0) * u::metres, rc * u::metres, b.cement}, b.paste);
        s.set_max_initial_overlap(0.9);
        s.set_time_step(0.5 * s.critical_time_step());
        s.step();
        REQUIRE(s.moisture_state(0) == liquid::state::suspension);
        REQUIRE(s.suspension_contact_count() == 1);
        const auto& p = s.particles();
        const pair_seen q = pair_as_seen(s);
        const Eigen::Vector3d n = q.n, vrel = q.vrel;
        const double dist = q.dist;
        // eq. (4) on the whole relative velocity
        const paste_layer eq4 = paste_pair_layer(q, rc, vrel.norm());
        const double h = eq4.h, g = eq4.gammadot;
        const Eigen::Vector3d layer = -eq4.force * vrel.normalized();
        // Hertz between the cores (R* = rc / 2, E* = E / (2 (1 - nu^2))), repulsive, on i along -n
        const double delta = std::max(0.0, 2 * rc - dist);
        const double e_star = 5e6 / (2 * (1 - 0.3 * 0.3));
        const Eigen::Vector3d hertz = -4.0 / 3.0 * e_star * std::sqrt(0.5 * rc) * std::pow(delta, 1.5) * n;
        const Eigen::Vector3d f0 = p.column<field::force>()[0].eigen();
        MESSAGE("core overlap " << delta << " m, layer h " << h << " m, gammadot " << g << " 1/s: force " << f0.transpose()
                                << " N, eq. (4) " << layer.transpose() << " N + Hertz " << hertz.norm() << " N");
        CHECK((f0 - layer - hertz).norm() < 1e-9 * (layer.norm() + hertz.norm()));
        CHECK(layer.dot(n) < 0);  // the squeeze resists the approach: a normal part
        if (!cores_touch) CHECK(delta == 0.0);
        else CHECK(hertz.norm() > 0.1 * layer.norm());
    }
    // the elastic default keeps Hertz on the outer spheres: the same film-film pair is repelled
    paste_setup b;
    auto& s = b.s;
    s.add_particle({u::xyz(0.0, 0.0, 0.0) * u::metres, b.rc * u::metres, b.cement}, b.paste);
    s.add_particle({u::xyz(2 * b.ro - 0.02e-3, 0.0, 0.0) * u::metres, b.rc * u::metres, b.cement}, b.paste);
    s.set_time_step(0.5 * s.critical_time_step());
    s.step();
    CHECK(s.particles().column<field::force>()[0][0] < 0);
    wet_contact::suspension_parameters bad;
    bad.films = wet_contact::film_contact(7);
    CHECK_THROWS_WITH_AS(s.set_suspension(bad), doctest::Contains("films"), invalid_parameter);
}

TEST_CASE("suspension: a suspension particle on a wall feels eq. (4) over its film, a liquid-slip wall none") {
    auto run = [](bool slip, bool moving_wall, bool mesh = false) {
        paste_setup b;
        auto& s = b.s;
        const auto cement = b.cement;
        const double rc = b.rc, ro = b.ro;
        geometry::rigid_motion slide;
        if (moving_wall) slide.velocity = u::xyz(-0.02, 0.0, 0.0) * u::metres_per_second;
        // the floor z = 0: a plane, or a square of two triangles
        const std::vector<Eigen::Vector3d> sq{{-0.01, -0.01, 0}, {0.01, -0.01, 0}, {0.01, 0.01, 0}, {-0.01, 0.01, 0}};
        const std::vector<std::array<std::uint32_t, 3>> tri{{0, 1, 2}, {0, 2, 3}};
        const auto floor = mesh ? s.add_wall(geometry::triangle_mesh::from_indexed(sq, tri, "floor"), cement, slide)
                                : s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, cement, slide);
        if (slip) s.set_liquid_slip(floor);
        const auto v0 = moving_wall ? u::xyz(0.0, 0.0, 0.0) : u::xyz(0.02, 0.0, 0.0);
        s.add_particle({u::xyz(0.0, 0.0, ro - 0.02e-3) * u::metres, rc * u::metres, cement, v0 * u::metres_per_second},
                       b.paste);
        s.set_time_step(0.5 * s.critical_time_step());
        s.step();
        REQUIRE(s.moisture_state(0) == liquid::state::suspension);
        const auto& p = s.particles();
        const Eigen::Vector3d f = p.column<field::force>()[0].eigen();
        const Eigen::Vector3d v = velocity_seen(s, 0), w = spin_seen(s, 0);  // as the force pass saw them
        const double z = p.column<field::position>()[0][2], R = p.column<field::radius>()[0];
        const Eigen::Vector3d n(0, 0, 1);
        const Eigen::Vector3d vwall = moving_wall ? Eigen::Vector3d(-0.02, 0, 0) : Eigen::Vector3d::Zero();
        const Eigen::Vector3d slipv = v + w.cross(-z * n) - vwall;  // contact point over the wall
        const Eigen::Vector3d vt = slipv - slipv.dot(n) * n;
        // eq. (4) from its parts: r = R, h = film - overlap, phi = (core / R)^3, k = 1 (first step)
        const double h = std::max(1e-5, (R - rc) - (R - z));
        const double g = vt.norm() / h;
        const double expect = 4 * std::numbers::pi * R * R * paste_stress(g) / (std::pow(rc / R, 3) * 1.0);
        const Eigen::Vector3d ft = f - f.dot(n) * n;
        const Eigen::Vector3d fw = s.wall_force(floor).si();
        return std::tuple{ft.norm(), expect, ft.dot(vt), (fw - fw.dot(n) * n + ft).norm()};
    };
    for (bool moving : {false, true}) {
        const auto [ft, expect, power, reaction] = run(false, moving);
        MESSAGE(std::string(moving ? "moving wall" : "sliding particle") << ": tangential force " << ft << " N, eq. (4) " << expect << " N");
        CHECK(ft == doctest::Approx(expect).epsilon(1e-9).scale(0));
        CHECK(power < 0);                    // it opposes the slip
        CHECK(reaction <= 1e-12 * expect);   // the wall takes the reaction
        const auto [ft_slip, e2, p2, r2] = run(true, moving);
        CHECK(ft_slip == 0.0);  // the liquid slips over this wall
        (void)e2;
        (void)p2;
        (void)r2;
        // a mesh floor: the same layer against its nearest feature (here the face)
        const auto [ft_mesh, e3, p3, r3] = run(false, moving, true);
        CHECK(ft_mesh == doctest::Approx(e3).epsilon(1e-9).scale(0));
        CHECK(p3 < 0);
        CHECK(r3 <= 1e-12 * e3);
    }
}

TEST_CASE("stress: wet laws at the edges of their range create no energy and no NaN") {
    using susp = scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::bridges_and_suspension>;
    SUBCASE("a very viscous paste at high shear, at the scene's own stability limit") {
        susp s;
        const auto cement = s.add_material({3150.0 * u::kilograms_per_cubic_metre, 5e6 * u::pascals, 0.3, "cement"});
        s.set_default_interaction({.restitution = 1.0, .friction = 0.0});
        auto model = liquid::water_cement_model();
        model.types[1].yield_stress = 500.0 * u::pascals;             // a stiff paste
        model.types[1].plastic_viscosity = 50.0 * u::pascal_seconds;  // 500x water's
        s.set_liquids(model);
        s.set_absorption(cement, {1e-13 * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
        s.set_suspension({.regularisation = 0.2 * u::seconds, .min_layer = 1e-6 * u::metres});
        const double rc = 0.5e-3, cap = liquid::cement_example().of_particle(rc, 1e-5);
        const double ro = std::cbrt(rc * rc * rc + 3 * cap / (4 * std::numbers::pi));
        const transfer::initial_liquid<2> paste{cap * u::cubic_metres, {0.5, 0.5}, 1e-5 * u::metres};
        // sliding at 5 m/s past each other: gammadot ~ 1e5 1/s in the thinnest layer
        s.add_particle({u::xyz(0.0, 0.0, 0.0) * u::metres, rc * u::metres, cement, u::xyz(0.0, 5.0, 0.0) * u::metres_per_second}, paste);
        s.add_particle({u::xyz(2 * ro - 0.1e-3, 0.0, 0.0) * u::metres, rc * u::metres, cement}, paste);
        s.set_max_initial_overlap(0.2);  // the films overlap by 0.1 mm: a thin layer
        // the stability limit is set by the viscous suspension contacts, and enforced
        s.set_time_step(2.0 * s.critical_time_step());
        CHECK(error_of([&] { s.run(1); }).find("Bingham") != std::string::npos);
        s.set_time_step(0.9 * s.critical_time_step());
        s.run(1);
        double e_last = s.kinetic_energy().value() + s.rotational_energy().value() + s.elastic_energy().value();
        bool rising = false;
        for (int k = 0; k < 2000; ++k) {
            s.run(5);
            const double e = s.kinetic_energy().value() + s.rotational_energy().value() + s.elastic_energy().value();
            REQUIRE(std::isfinite(e));
            if (e > e_last * (1 + 1e-9) + 1e-18) rising = true;
            e_last = e;
        }
        CHECK_FALSE(rising);  // the viscous law only dissipates at the scene's step
    }
    SUBCASE("a very viscous paste sliding fast on a fixed wall, at the scene's own stability limit") {
        susp s;
        const auto cement = s.add_material({3150.0 * u::kilograms_per_cubic_metre, 5e6 * u::pascals, 0.3, "cement"});
        s.set_default_interaction({.restitution = 1.0, .friction = 0.0});
        auto model = liquid::water_cement_model();
        model.types[1].yield_stress = 500.0 * u::pascals;
        model.types[1].plastic_viscosity = 50.0 * u::pascal_seconds;
        s.set_liquids(model);
        s.set_absorption(cement, {1e-13 * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
        s.set_suspension({.regularisation = 0.2 * u::seconds, .min_layer = 1e-6 * u::metres});
        const double rc = 0.5e-3, cap = liquid::cement_example().of_particle(rc, 1e-5);
        const double ro = std::cbrt(rc * rc * rc + 3 * cap / (4 * std::numbers::pi));
        s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, cement);
        s.set_gravity(u::xyz(0.0, 0.0, -9.81) * u::metres_per_second_squared);  // keeps it on the wall
        s.add_particle({u::xyz(0.0, 0.0, ro - 1e-6) * u::metres, rc * u::metres, cement, u::xyz(5.0, 0.0, 0.0) * u::metres_per_second},
                       {cap * u::cubic_metres, {0.5, 0.5}, 1e-5 * u::metres});
        s.set_time_step(0.9 * s.critical_time_step());
        auto energy = [&] {
            return s.kinetic_energy().value() + s.rotational_energy().value() + s.elastic_energy().value() +
                   s.potential_energy().value();
        };
        s.run(1);
        double e_last = energy();
        bool rising = false;
        for (int k = 0; k < 2000; ++k) {
            s.run(5);
            const double e = energy();
            REQUIRE(std::isfinite(e));
            if (e > e_last + 1e-9 * std::abs(e_last) + 1e-15) rising = true;
            e_last = e;
        }
        const double vx = s.particles().column<field::velocity>()[0][0];
        MESSAGE("sliding speed 5 m/s -> " << vx << " m/s over " << s.steps() << " steps");
        CHECK(vx < 4.0);      // the layer on the wall acted (frictionless, it would keep 5 m/s)
        CHECK_FALSE(rising);  // a fixed wall's Bingham layer only dissipates
    }
    SUBCASE("tiny films and bridges at the rupture distance stay finite") {
        bridge_setup b;
        // a film of 1e-20 m^3 (V* = 1e-11, far below Mikami's fit range) and one at 1e-9
        const auto i = b.moist(0, 0, -0.2, 0, 1e-20), j = b.moist(2.07e-3, 0, 0.2, 0, 1e-9);
        b.s.set_time_step(2e-7 * u::seconds);
        for (int k = 0; k < 3000; ++k) {
            b.s.run(1);
            const auto& f = b.s.particles().column<field::force>();
            REQUIRE(std::isfinite(f[0][0]));
            REQUIRE(std::isfinite(f[1][0]));
        }
        (void)i;
        (void)j;
    }
}

TEST_CASE("bridges: the viscous (lubrication) force of the bridge liquid follows Reynolds' law") {
    using viscous = scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::viscous_bridges>;
    const double L = 1e-10;
    auto make = [&](viscous& s, double eta) {
        const auto gravel = s.add_material({2650.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "gravel"});
        s.set_default_interaction({.restitution = 0.5, .friction = 0.3});
        auto model = liquid::water_cement_model();
        model.types[0].viscosity = eta * u::pascal_seconds;
        s.set_liquids(model);
        s.set_absorption(gravel, {1e-9 * u::square_metres, liquid::gravel_example(), 1e-3 * u::metres});
        for (double x : {0.0, 2.0002e-3})
            s.add_particle({u::xyz(x, 0.0, 0.0) * u::metres, 1e-3 * u::metres, gravel,
                            u::xyz(x > 0 ? 0.5 : -0.5, 0.0, 0.0) * u::metres_per_second},
                           {L * u::cubic_metres, {1.0, 0.0}, 1e-3 * u::metres});
    };
    viscous s;
    make(s, 0.05);  // a viscous liquid, so that the term shows
    s.set_time_step(0.5 * s.critical_time_step());
    s.step();
    const double R0 = double(s.particles().column<field::radius>()[0]), dt = s.time_step();
    double worst = 0;
    int samples = 0;
    for (int k = 0; k < 20000 && samples < 200; ++k) {
        s.step();
        const auto& p = s.particles();
        const double gap = (p.column<field::position>()[1] - p.column<field::position>()[0]).norm() - 2 * R0;
        if (!(gap > 1e-6 && gap < 0.9 * std::cbrt(L))) continue;
        // the velocities the force pass saw: v = v_half + dt/2 f/m
        auto vh = [&](std::size_t i) {
            return double(p.column<field::velocity>()[i][0]) - 0.5 * dt * double(p.column<field::force>()[i][0]) / double(p.column<field::mass>()[i]);
        };
        const double vn = vh(0) - vh(1);  // i's approach speed towards j (negative: separating)
        const double rs = R0 / 2, h = std::max(gap, 0.01 * rs);
        const double expect = mikami_equal(R0, gap, L, 0.0728, 0.0) - 6 * std::numbers::pi * 0.05 * rs * rs * vn / h;
        worst = std::max(worst, std::abs(double(p.column<field::force>()[0][0]) - expect) / std::abs(expect));
        ++samples;
    }
    MESSAGE("bridge + lubrication vs Mikami + Reynolds over " << samples << " samples: " << worst);
    CHECK(samples > 50);
    CHECK(worst < 1e-9);
    // the step limit counts the lubrication damping: with a 100x more viscous liquid it is
    // 2 m*/(12 c), m* = m/2, c = 6 pi eta R*^2 / (0.01 R*), below the dry limit
    viscous thick;
    make(thick, 5.0);
    const double limit = thick.critical_time_step().value();  // counts the films in mass and radius
    const double mass = thick.particles().column<field::mass>()[0];
    const double rs = double(thick.particles().column<field::radius>()[0]) / 2;
    const double c = 6 * std::numbers::pi * 5.0 * rs * rs / (0.01 * rs);
    MESSAGE("lubrication step limit " << limit << " s, expected " << 2 * 0.5 * mass / (12 * c) << " s");
    CHECK(limit == doctest::Approx(2 * 0.5 * mass / (12 * c)).epsilon(1e-9).scale(0));
}
