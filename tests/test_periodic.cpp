// The periodic box with Lees-Edwards shear (geometry/periodic.hpp, boundary::lees_edwards),
// checked against numbers from outside the code: Hertz's force for a pair that touches through
// a sliding y face, the Love-Weber stress of a compressed simple-cubic lattice (every bond through
// a face counted), the conservation of the peculiar momentum in sheared flow across many
// rebuilds and wraps, the thread-count independence, and the input checks.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include <wetdem/wetdem.hpp>

#include "errors.hpp"
#include "threads.hpp"

using namespace wetdem;
namespace u = wetdem::units;

namespace {
const material grain{2500.0 * u::kilograms_per_cubic_metre, 1.0e7 * u::pascals, 0.3, "grain"};
using frictionless = contact::model<contact::normal::hertz, contact::tangential::none, contact::rolling::none,
                                    contact::dashpot::as_integrated>;
using sheared_box = scene<frictionless, integrate::velocity_verlet<>, neighbour::verlet_list<>, boundary::lees_edwards>;

/// Hertz: F = 4/3 E* sqrt(R*) delta^1.5 with 1/E* = 2 (1 - nu^2) / E for two equal materials.
double hertz(double delta, double r1, double r2) {
    const double e_star = grain.youngs_modulus.si() / (2 * (1 - grain.poisson_ratio * grain.poisson_ratio));
    return 4.0 / 3.0 * e_star * std::sqrt(r1 * r2 / (r1 + r2)) * std::pow(delta, 1.5);
}

Eigen::Vector3d force_of(const auto& s, std::size_t i) {
    return s.particles().template column<field::force>()[i].template cast<double>().eigen();
}
}  // namespace

TEST_CASE("lees-edwards: a pair touching through the sliding y face feels Hertz's force, and the image's velocity") {
    const double r = 1e-3, L = 1e-2, offset = 3.3e-3;
    // i near the top face; j's image above it at separation s (j itself sits near the bottom,
    // back by the offset in x)
    const Eigen::Vector3d xi(5e-3, L - 0.5e-3, 5e-3), sep(0.3e-3, 1.87e-3, 0.2e-3);
    const Eigen::Vector3d xj_image = xi + sep;
    const Eigen::Vector3d xj(xj_image[0] - offset, xj_image[1] - L, xj_image[2]);
    const double delta = 2 * r - sep.norm();
    REQUIRE(delta > 0);
    for (const double rate : {0.0, 40.0}) {
        CAPTURE(rate);
        sheared_box s;
        const auto m = s.add_material(grain);
        s.set_default_interaction({.restitution = 0.5, .friction = 0.0});
        s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(L, L, L) * u::metres, rate * u::per_second,
                           offset * u::metres);
        const auto id_i = s.add_particle({u::xyz(xi[0], xi[1], xi[2]) * u::metres, r * u::metres, m});
        const auto id_j = s.add_particle({u::xyz(xj[0], xj[1], xj[2]) * u::metres, r * u::metres, m});
        // j moves back at the sliding speed: its image above stands still next to i, so the
        // dashpot sees no approach and the force is Hertz's alone
        s.particles().column<field::velocity>()[1] = Eigen::Vector3d(-rate * L, 0, 0);
        s.set_max_initial_overlap(0.5);
        s.set_time_step(1e-7 * u::seconds);
        s.prepare();
        const Eigen::Vector3d fi = force_of(s, *s.index_of(id_i)), fj = force_of(s, *s.index_of(id_j));  // (sorted)
        const Eigen::Vector3d want = -hertz(delta, r, r) * sep.normalized();  // pushes i away from j's image
        CHECK((fi - want).norm() / want.norm() < 1e-12);
        CHECK((fi + fj).norm() / want.norm() < 1e-14);
        CHECK(s.contact_count() == 1);
        // the virial of the one contact: sigma = -(1/V) d (x) f, d = x_i - x_j's image = -sep
        const Eigen::Matrix3d sigma = s.contact_stress();
        const Eigen::Matrix3d expect = -((-sep) * want.transpose()) / (L * L * L);
        CHECK((sigma - expect).norm() / expect.norm() < 1e-12);
    }
}

TEST_CASE("lees-edwards: the stress of a compressed simple-cubic lattice counts every bond through the faces") {
    // n^3 spheres of radius R on a lattice of spacing a < 2R filling the box: each sphere has six
    // bonds (three per sphere counted once), each carrying Hertz's force at overlap 2R - a. The
    // Love-Weber stress is -(N a F / V) on the diagonal (compression) and zero off it. A bond
    // missed at a face, or one counted twice, shows as a 1/n error.
    const int n = 5;
    const double R = 1e-3, a = 1.99e-3, L = n * a;
    sheared_box s;
    const auto m = s.add_material(grain);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.0});
    // a sliding offset of whole lattice cells keeps the lattice continuous through the y faces
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(L, L, L) * u::metres, 0.0 * u::per_second, 2 * a * u::metres);
    for (int ix = 0; ix < n; ++ix)
        for (int iy = 0; iy < n; ++iy)
            for (int iz = 0; iz < n; ++iz)
                s.add_particle({u::xyz((ix + 0.5) * a, (iy + 0.5) * a, (iz + 0.5) * a) * u::metres, R * u::metres, m});
    s.set_time_step(1e-7 * u::seconds);
    s.prepare();
    const double N = n * n * n, F = hertz(2 * R - a, R, R);
    CHECK(s.contact_count() == std::size_t(3 * N));
    const Eigen::Matrix3d sigma = s.contact_stress();
    const double want = -N * a * F / (L * L * L);
    for (int d = 0; d < 3; ++d) CHECK(std::abs(sigma(d, d) - want) / std::abs(want) < 1e-12);
    CHECK(sigma.cwiseAbs().sum() - sigma.diagonal().cwiseAbs().sum() < 1e-12 * std::abs(want));
    // every sphere is balanced
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) worst = std::max(worst, force_of(s, i).norm());
    CHECK(worst < 1e-12 * F);
}

namespace {
/// Peculiar momentum sum m (v - gammadot (y - y_c) e_x): conserved by pair forces in homogeneous
/// shear (d/dt = -gammadot P_y e_x, P_y = 0) and unchanged by a wrap through a y face.
template <class S>
Eigen::Vector3d peculiar_momentum(const S& s) {
    const auto& p = s.particles();
    const auto& x = p.template column<field::position>();
    const auto& v = p.template column<field::velocity>();
    const auto& m = p.template column<field::mass>();
    Eigen::Vector3d P = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
        Eigen::Vector3d w = v[i].template cast<double>().eigen();
        w[0] -= s.box().streaming_velocity(double(x[i][1]));
        P += double(m[i]) * w;
    }
    return P;
}

template <class S>
void sheared_gas(S& s, unsigned seed, double rate) {
    const double L = 1.2e-2, r = 0.5e-3;
    const auto m = s.add_material(grain);
    s.set_default_interaction({.restitution = 0.7, .friction = 0.4});
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(L, L, L) * u::metres, rate * u::per_second);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0, L), ur(0.8 * r, r);
    std::normal_distribution<double> nv(0.0, 0.05);
    // a 10 x 10 x 10 lattice, jittered: no overlaps; velocities the streaming profile plus noise
    // of zero mean
    const int k = 10;
    const double a = L / k;
    std::vector<Eigen::Vector3d> noise;
    for (int ix = 0; ix < k; ++ix)
        for (int iy = 0; iy < k; ++iy)
            for (int iz = 0; iz < k; ++iz) {
                const Eigen::Vector3d x((ix + 0.5) * a, (iy + 0.5) * a, (iz + 0.5) * a);
                s.add_particle({u::xyz(x[0], x[1], x[2]) * u::metres, ur(rng) * u::metres, m});
                noise.emplace_back(nv(rng), nv(rng), nv(rng));
            }
    auto& v = s.particles().template column<field::velocity>();
    const auto& x = s.particles().template column<field::position>();
    const auto& mass = s.particles().template column<field::mass>();
    Eigen::Vector3d P = Eigen::Vector3d::Zero();  // no net peculiar momentum: P_y = 0 keeps P_x still
    double M = 0;
    for (std::size_t i = 0; i < noise.size(); ++i) {
        P += double(mass[i]) * noise[i];
        M += double(mass[i]);
    }
    for (std::size_t i = 0; i < noise.size(); ++i) {
        Eigen::Vector3d w = noise[i] - P / M;
        w[0] += s.box().streaming_velocity(double(x[i][1]));
        v[i] = w;
    }
    s.set_time_step(2e-6 * u::seconds);
}
}  // namespace

TEST_CASE("lees-edwards: sheared flow conserves the peculiar momentum through rebuilds and wraps, on one thread and two") {
    using rough_box = scene<contact::hertz_mindlin<>, neighbour::verlet_list<>, boundary::lees_edwards>;
    rough_box s;
    sheared_gas(s, 3, 50.0);
    s.prepare();
    const Eigen::Vector3d P0 = peculiar_momentum(s);
    double scale = 0;  // sum m |v|: the size round-off is relative to
    {
        const auto& v = s.particles().column<field::velocity>();
        const auto& m = s.particles().column<field::mass>();
        for (std::size_t i = 0; i < s.size(); ++i) scale += double(m[i]) * v[i].norm();
    }
    s.run(20000);  // 0.04 s: the box slides 2 of its lengths
    const Eigen::Vector3d P1 = peculiar_momentum(s);
    MESSAGE("rebuilds " << s.rebuilds() << ", contacts " << s.contact_count() << ", |dP|/sum m|v| "
                        << (P1 - P0).norm() / scale << ", offset " << s.box().offset);
    CHECK(s.rebuilds() > 50);
    CHECK((P1 - P0).norm() / scale < 1e-10);
    // every particle was brought back into the box at the last build and moved less than the skin since
    const auto& x = s.particles().column<field::position>();
    const auto& b = s.box();
    double out = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (int d = 0; d < 3; ++d)
            out = std::max({out, b.lo[d] - double(x[i][d]), double(x[i][d]) - (b.lo[d] + b.size[d])});
    CHECK(out < s.neighbour_search().skin());

    // the same run on two threads
    rough_box t;
    sheared_gas(t, 3, 50.0);
    run_on_threads(t, 2, 20000);
    const auto xs = in_id_order<field::position>(s);
    const auto y = in_id_order<field::position>(t);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) worst = std::max(worst, (xs[i] - y[i]).norm());
    MESSAGE("largest position difference 1 vs 2 threads: " << worst << " m");
    CHECK(worst < 1e-9);
}

TEST_CASE("lees-edwards: between builds the pair loop sees every touching pair (a brute-force image search)") {
    // the lists are rebuilt on the grains' displacement less the streaming one, plus the
    // streaming motion's relative displacement across the list range. Every 10 steps an O(N^2)
    // search over the nearest images finds the touching pairs: each must be listed with that
    // image and have been evaluated as touching in the last step (its `closed` flag).
    using rough_box = scene<contact::hertz_mindlin<>, neighbour::verlet_list<>, boundary::lees_edwards>;
    for (const double skin : {4e-5, 4e-4}) {
        CAPTURE(skin);
        rough_box s;
        s.neighbour_search().set_skin(skin * u::metres);
        sheared_gas(s, 5, 400.0);  // streaming approach (~1 m/s over the list range) well above the noise
        std::size_t touching = 0, missed = 0, wrong_image = 0;
        for (int q = 0; q < 500; ++q) {
            s.run(10);
            const auto& x = s.particles().column<field::position>();
            const auto& r = s.particles().column<field::radius>();
            const auto& pl = s.pairs();
            for (std::size_t i = 0; i < s.size(); ++i)
                for (std::size_t j = i + 1; j < s.size(); ++j) {
                    Eigen::Vector3d d = (x[j] - x[i]).template cast<double>().eigen();
                    s.box().nearest(d);
                    if (!(d.norm() < double(r[i] + r[j]))) continue;
                    ++touching;
                    bool seen = false;
                    for (auto k = pl.topo.row[i]; k < pl.topo.row[i + 1]; ++k)
                        if (pl.topo.partner[k] == j) {
                            seen = pl.closed[k] != 0;
                            // the listed image is the nearest one
                            const Eigen::Vector3d through =
                                (x[j] - x[i]).template cast<double>().eigen() + s.box().shift(pl.topo.image[k]);
                            if (!((through - d).norm() < 1e-12)) ++wrong_image;
                        }
                    if (!seen) ++missed;
                }
        }
        MESSAGE("skin " << skin << " m: " << s.rebuilds() << " rebuilds in 5000 steps, " << touching
                        << " touching pairs checked, " << missed << " missed, " << wrong_image << " with another image");
        CHECK(touching > 1000);
        CHECK(missed == 0);
        CHECK(wrong_image == 0);
    }
}

TEST_CASE("lees-edwards: bad boxes are named") {
    sheared_box s;
    const auto m = s.add_material(grain);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.0});
    CHECK_THROWS_WITH_AS(s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(1, 0, 1) * u::metres, 1.0 * u::per_second),
                         doctest::Contains("periodic box length y"), invalid_parameter);
    CHECK_THROWS_WITH_AS(s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(1, 1, 1) * u::metres,
                                            std::nan("") * u::per_second),
                         doctest::Contains("shear_rate"), invalid_parameter);
    // a box too small for its particles' cutoffs
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(5e-3, 5e-2, 5e-2) * u::metres, 1.0 * u::per_second);
    s.add_particle({u::xyz(1e-3, 1e-2, 1e-2) * u::metres, 1e-3 * u::metres, m});
    s.set_time_step(1e-7 * u::seconds);
    CHECK_THROWS_WITH_AS(s.prepare(), doctest::Contains("edge x"), state_error);
    // a periodic scene without its box
    sheared_box t;
    const auto mt = t.add_material(grain);
    t.set_default_interaction({.restitution = 0.5, .friction = 0.0});
    t.add_particle({u::xyz(1e-3, 1e-2, 1e-2) * u::metres, 1e-3 * u::metres, mt});
    t.set_time_step(1e-7 * u::seconds);
    CHECK_THROWS_WITH_AS(t.prepare(), doctest::Contains("set_lees_edwards"), state_error);
}
