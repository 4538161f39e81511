// Liquid bridge (paper eq. 3): conventions of contact/liquid_bridge.hpp and input validation.
// The CLI test tests/cli/check_bridge.py compares the numbers with an independent implementation.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <wetdem/contact/liquid_bridge.hpp>

using namespace wetdem;
namespace b = contact::bridge;

namespace {
double rel(double a, double c) { return std::abs(a - c) / std::abs(c); }
const auto water = 0.0728 * units::newtons_per_metre;
}  // namespace

TEST_CASE("equal spheres: eq. (3) is Mikami's pi R gamma F*") {
    const double r = 1e-3, v = 1e-3 * r * r * r, gamma = 0.0728, theta = 0.2;
    const auto lb = b::liquid_bridge::from_si(gamma, theta);
    for (double h : {0.0, 0.01 * r, 0.05 * r}) {
        const double ref = std::numbers::pi * r * gamma * b::mikami_fstar(h / r, v / (r * r * r), theta);
        CHECK(rel(lb.force(r, r, h, v), ref) < 1e-13);
    }
}

TEST_CASE("log10 reading: F* at contact, V* = 1e-3, theta = 0") {
    // L = -3: B = 0.057 + 0.48, C = 0.078 - 0.0126
    CHECK(rel(b::mikami_fstar(0.0, 1e-3, 0.0), std::exp(0.537) + 0.0654) < 1e-12);
}

TEST_CASE("unequal spheres and walls use R = 2 r_harm") {
    const double r1 = 1e-3, r2 = 3e-3, v = 2e-12, h = 2e-5;
    const double rh = r1 * r2 / (r1 + r2), big = 2 * rh;
    const auto lb = b::liquid_bridge::from_si(0.05, 0.1);
    const double ref = 2 * std::numbers::pi * rh * 0.05 * b::mikami_fstar(h / big, v / (big * big * big), 0.1);
    CHECK(rel(lb.force(r1, r2, h, v), ref) < 1e-13);
    // a wall is the limit of an infinitely large sphere
    CHECK(rel(lb.force_wall(r1, h, v), lb.force(r1, 1e9 * r1, h, v)) < 1e-6);
    CHECK(rel(lb.rupture_distance_wall(r1, v), std::cbrt(v) * 1.05) < 1e-13);
}

TEST_CASE("rupture: force vanishes at and beyond S_c, both rupture laws") {
    const double r = 1e-3, v = 1e-2 * r * r * r, theta = 0.3;
    for (auto rl : {b::rupture_law::lian, b::rupture_law::willett}) {
        for (auto fl : {b::force_law::mikami, b::force_law::willett, b::force_law::willett_full}) {
            const auto lb = b::liquid_bridge::from_si(0.07, theta, fl, rl);
            const double sc = lb.rupture_distance(r, r, v);
            CHECK(lb.force(r, r, sc * (1 - 1e-9), v) > 0);
            CHECK(lb.force(r, r, sc, v) == 0);
            CHECK(lb.force(r, r, 2 * sc, v) == 0);
            CHECK(lb.force(r, r, -1e-5, v) == doctest::Approx(lb.force(r, r, 0.0, v)).epsilon(1e-14).scale(0));
        }
    }
    const double lian = (1 + theta / 2) * std::cbrt(v);
    CHECK(rel(b::lian_rupture_distance(v, theta), lian) < 1e-14);
    CHECK(rel(b::willett_rupture_distance(r / 2, v, theta),
              (1 + theta / 2) * (std::cbrt(v) + 0.1 * std::cbrt(v) * std::cbrt(v) / r)) < 1e-14);
}

TEST_CASE("holds() is gap < rupture_distance() without the cube root, holding_force() is force() while it holds") {
    // the scene's rupture test and force; away from a rounding tie they must agree exactly
    std::uint64_t seed = 12345;
    auto uniform = [&seed] {  // splitmix64 to [0, 1)
        std::uint64_t z = (seed += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    int checked = 0;
    for (auto rl : {b::rupture_law::lian, b::rupture_law::willett}) {
        for (int n = 0; n < 20000; ++n) {
            const double theta = 0.6 * uniform(), r1 = 1e-4 * std::pow(100.0, uniform()), r2 = 1e-4 * std::pow(100.0, uniform());
            const double rh = r1 * r2 / (r1 + r2), big = 2 * rh, v = std::pow(10.0, -6 + 5 * uniform()) * big * big * big;
            const auto lb = b::liquid_bridge::from_si(0.07, theta, b::force_law::mikami, rl);
            const double sc = lb.rupture_distance(r1, r2, v), gap = sc * (2.2 * uniform() - 0.1);
            const double sw = lb.rupture_distance_wall(r1, v);
            if (std::abs(gap - sc) > 1e-12 * sc) {
                CHECK(lb.holds(r1, r2, gap, v) == (gap < sc));
                if (lb.holds(r1, r2, gap, v)) CHECK(rel(lb.holding_force(r1, r2, gap, v), lb.force(r1, r2, gap, v)) < 1e-14);
                ++checked;
            }
            if (std::abs(gap - sw) > 1e-12 * sw) CHECK(lb.holds_wall(r1, gap, v) == (gap < sw));
        }
    }
    CHECK(checked > 39000);
    const auto lb = b::liquid_bridge::from_si(0.07, 0.2);
    CHECK(lb.holding_force(1e-3, 1e-3, 0.0, 0.0) == 0);  // an empty bridge: no force, no NaN
}

TEST_CASE("empty bridges carry no force, float and double agree") {
    const auto lb = b::liquid_bridge::from_si(0.07, 0.2);
    CHECK(lb.force(1e-3, 1e-3, 0.0, 0.0) == 0);
    CHECK(lb.force(1e-3, 1e-3, -1e-6, 0.0) == 0);
    const double d = lb.force(1e-3, 2e-3, 1e-5, 1e-12);
    const float f = lb.force(1e-3f, 2e-3f, 1e-5f, 1e-12f);
    CHECK(rel(f, d) < 1e-5);
}

TEST_CASE("Willett closed form at contact is 2 pi R gamma cos(theta)") {
    const double r = 2e-3, theta = 0.5;
    const auto lb = b::liquid_bridge::from_si(0.07, theta, b::force_law::willett);
    CHECK(rel(lb.force(r, r, 0.0, 1e-12), 2 * std::numbers::pi * r * 0.07 * std::cos(theta)) < 1e-13);
}

TEST_CASE("validity flags Mikami's fit range, the force evaluates anyway") {
    CHECK(b::validity(0.0, 1e-3, 0.1).all());
    CHECK_FALSE(b::validity(0.0, 1e-6, 0.1).volume);
    CHECK_FALSE(b::validity(0.0, 0.5, 0.1).volume);
    CHECK_FALSE(b::validity(0.0, 1e-3, 50 * std::numbers::pi / 180).angle);
    CHECK_FALSE(b::validity(1.0, 1e-3, 0.1).gap);
    CHECK(std::isfinite(b::mikami_force(0.5e-3, 0.0, 1e-18, 0.07, 1.2)));
}

TEST_CASE("regime from saturation: funicular keeps the pair bridge") {
    CHECK(b::classify_saturation(0.1) == b::regime::pendular);
    CHECK(b::classify_saturation(0.25) == b::regime::pendular);
    CHECK(b::classify_saturation(0.5) == b::regime::funicular);
    CHECK(b::classify_saturation(0.9) == b::regime::capillary);
    CHECK(b::pair_bridge_applies(b::regime::funicular));
    CHECK_FALSE(b::pair_bridge_applies(b::regime::capillary));
}

TEST_CASE("liquid_bridge validates, naming parameter and value") {
    using units::si::radians;
    const auto theta = 0.3 * radians;
    const b::liquid_bridge lb(water, theta);
    CHECK(lb.surface_tension == doctest::Approx(0.0728));
    CHECK(lb.contact_angle == doctest::Approx(0.3));
    auto bad = [](auto&& f, const char* param, double value) {
        try {
            f();
            FAIL("no error for ", param);
        } catch (const invalid_parameter& e) {
            CHECK(e.parameter() == param);
            CHECK(e.value() == doctest::Approx(value));
        }
    };
    bad([] { b::liquid_bridge::from_si(-0.07, 0.1); }, "surface_tension", -0.07);
    bad([&] { b::liquid_bridge(water, -0.1 * radians); }, "contact_angle", -0.1);
    bad([&] { b::liquid_bridge(water, 1.6 * radians); }, "contact_angle", 1.6);
    bad([&] { b::liquid_bridge(water, std::numbers::pi / 2 * radians); }, "contact_angle", std::numbers::pi / 2);
    using units::metres;
    const auto r = 1e-3 * metres, gap = 1e-5 * metres;
    const units::liquid_volume v = 1e-12 * units::cubic_metres, neg = -1e-12 * units::cubic_metres;
    CHECK(lb.force(r, r, gap, v).value() == doctest::Approx(lb.force(1e-3, 1e-3, 1e-5, 1e-12)));
    CHECK(lb.rupture_distance(r, r, v).value() == doctest::Approx(lb.rupture_distance(1e-3, 1e-3, 1e-12)));
    bad([&] { (void)lb.force(r, r, gap, neg); }, "volume", -1e-12);
    bad([&] { (void)lb.force_wall(r, gap, neg); }, "volume", -1e-12);
    bad([&] { (void)lb.rupture_distance(r, r, neg); }, "volume", -1e-12);
    bad([&] { (void)lb.force(-1.0 * r, r, gap, v); }, "r1", -1e-3);
}
