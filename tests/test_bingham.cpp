// Suspension contact (paper section 4.2, eq. 4): contact/bingham.hpp against numbers from outside
// the code: the exact stress of a simple-cubic network under prescribed affine shear, the Rumpf
// factors 4/pi and 4/5 of an isotropic network (averages over the unit sphere), the closed-form
// explicit relaxation of a viscous pair, and the input validation.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>
#include <wetdem/contact/bingham.hpp>

using namespace wetdem;
namespace s = contact::suspension;
using v3 = vec3<double>;

namespace {
double rel(double a, double c) { return std::abs(a - c) / std::abs(c); }

/// Uniform doubles in [0, 1) from splitmix64: the same sequence on every platform and library.
struct splitmix {
    std::uint64_t x;
    double operator()() {
        std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return double(z >> 11) * 0x1.0p-53;
    }
};

// Geometry shared by the network tests: touching outer spheres of radius R (branch d = 2R), each
// with a liquid film t around its core, so the layer between the cores is h = 2t.
constexpr double R = 1e-3, film = 5e-5, d = 2 * R, h = 2 * film;

/// Love-Weber stress of a set of contacts, sigma_ab = (1/V) sum_c f_a l_b, with f the force on a
/// particle from its partner and l the branch from that particle to the partner (tension
/// positive; a contact counted once: both ends give the same product). For a contact with unit
/// normal n pointing from j to i, l = x_j - x_i = -d n and f is the force on i.
struct stress_sum {
    double xy = 0, yx = 0;
    void add(const v3& f_on_i, const v3& n) {
        xy += f_on_i[0] * (-d * n[1]);
        yx += f_on_i[1] * (-d * n[0]);
    }
};

/// Affine simple shear v = gammadot y e_x: v_i - v_j = gammadot (x_i - x_j)_y e_x, plus the slip
/// of the contact points when every particle spins with omega (contact of i at x_i - R n, of j
/// at x_j + R n): v_rel = gammadot d n_y e_x - 2 R omega x n.
v3 affine_slip(const v3& n, double gammadot, const v3& omega = v3::Zero()) {
    return v3(gammadot * d * n[1], 0, 0) - 2 * R * cross(omega, n);
}

template <class F>
void check_error(F&& f, const std::string& name, double value) {
    try {
        f();
        FAIL("no error for " << name);
    } catch (const invalid_parameter& e) {
        CHECK(e.parameter() == name);
        CHECK(e.value() == value);
        const std::string w = e.what();
        CHECK(w.find("'" + name + "' = ") != std::string::npos);
    }
}
}  // namespace

TEST_CASE("simple-cubic network under affine shear: the contact-force stress is tau(gammadot d/h), exactly") {
    // Derivation. Particles on a simple-cubic lattice of spacing d = 2R: 6 contacts each (k = 6),
    // solid fraction phi = (4/3 pi R^3) / d^3 = pi/6, so phi k = pi and eq. (4) gives
    // F = 4 pi R^2 tau / (phi k) = 4 R^2 tau = d^2 tau. Under v = gammadot y e_x the x- and
    // z-bonds have no relative velocity; each y-bond (n = +-e_y) slips by gammadot d along x,
    // wholly tangential, so its layer shears at gammadot_c = gammadot d / h and carries
    // F = d^2 tau(gammadot_c) along x. One y-bond per particle and V = d^3 per particle:
    //   sigma_xy = (1/V) sum f_x l_y = d^2 tau d / d^3 = tau(gammadot_c),  sigma_yx = 0.
    // The Rumpf factor is exact here because every stress-carrying bond is normal to the shear
    // plane and phi k / (4 pi R^2) is exactly the bond count per area of that plane, 1 / d^2. The
    // flow curve is therefore tau0 + mu_p (d/h) gammadot: the macroscopic rate is amplified by
    // d/h = 20 in the layer (the contact's own rate, as eq. (4)'s heuristic defines it).
    const double tau0 = 20.0, mu_p = 0.1;
    // m gammadot_c >= 100 below: the regularisation's tau0 exp(-m gammadot_c) is < 1e-40 Pa
    const auto law = s::suspension_contact(s::bingham::from_si(tau0, mu_p, 10.0), 1e-6 * units::metres);
    const double phi = std::numbers::pi / 6, k = 6;
    const int n_side = 4;
    const double volume = n_side * n_side * n_side * d * d * d;
    const v3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    for (double gammadot : {0.5, 1.0, 2.0, 5.0, 10.0, 100.0}) {
        stress_sum sum;
        int bonds = 0;
        // each particle's +x, +y, +z neighbour (periodic lattice): 3 N contacts
        for (int p = 0; p < n_side * n_side * n_side; ++p)
            for (const v3& n : axes) {
                const auto res = law.force(n, affine_slip(n, gammadot), R, 2 * film, 0.0, phi, k);
                sum.add(res.force, n);
                ++bonds;
            }
        CHECK(bonds == 3 * 64);
        const double expected = tau0 + mu_p * gammadot * d / h;  // computed here, not by the law
        CHECK(rel(sum.xy / volume, expected) < 1e-13);
        CHECK(std::abs(sum.yx / volume) < 1e-13 * expected);
        // and the network helper predicts the same flow curve
        const auto app = s::apparent_flow_curve({tau0, mu_p}, s::simple_cubic_network, d, h);
        CHECK(rel(app.tau0 + app.mu_p * gammadot, expected) < 1e-14);
    }
}

TEST_CASE("simple-cubic network with the particles spinning at the vorticity: the slip halves, sigma symmetric") {
    // With omega = -gammadot/2 e_z (what free particles do under simple shear) a y-bond slips by
    // gammadot d - gammadot R = gammadot R along x and an x-bond by gammadot R along y: both carry
    // d^2 tau(gammadot R / h), so sigma_xy = sigma_yx = tau0 + mu_p (R/h) gammadot. The kinematic
    // factors of MODELS.md (and `network_factors`) are those of non-rotating particles.
    const double tau0 = 20.0, mu_p = 0.1, phi = std::numbers::pi / 6, k = 6;
    const auto law = s::suspension_contact(s::bingham::from_si(tau0, mu_p, 10.0), 1e-6 * units::metres);
    const v3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (double gammadot : {1.0, 10.0}) {
        const v3 omega(0, 0, -gammadot / 2);
        stress_sum sum;
        for (const v3& n : axes) sum.add(law.force(n, affine_slip(n, gammadot, omega), R, 2 * film, 0.0, phi, k).force, n);
        const double expected = tau0 + mu_p * gammadot * R / h;
        CHECK(rel(sum.xy / (d * d * d), expected) < 1e-13);
        CHECK(rel(sum.yx / (d * d * d), expected) < 1e-13);
    }
}

TEST_CASE("random isotropic network: apparent yield factor ~ 4/pi, viscous factor ~ 4/5 (1.6 r/h), straight flow curve") {
    // Contacts with unit normals uniform on the sphere, branch d = 2R; N_p = 2 N_c / k particles of
    // solid fraction phi fill V = N_p (4/3 pi R^3) / phi. With F = 4 pi R^2 tau / (phi k) and the
    // slip of a bond gammadot d n_y sqrt(1 - n_x^2) along its tangential unit t (t_x l_y > 0):
    //   sigma_xy = 3 < tau(gammadot_c) |n_y| sqrt(1 - n_x^2) >,
    // so the yield stress appears as 3 <|n_y| sqrt(1 - n_x^2)> tau0 = (4/pi) tau0 = 1.273 tau0 and
    // the viscosity as 3 <n_y^2 (1 - n_x^2)> (d/h) mu_p = (4/5)(2R/h) mu_p = 1.6 (R/h) mu_p
    // (averages over the unit sphere: 4/(3 pi) and 4/15). MODELS.md: ~1.27 and ~1.6 mu_p (r/h).
    const double phi = 0.6, k = 6, gammadot = 1.0;
    const std::size_t n_contacts = 200000;
    const double volume = (2.0 * double(n_contacts) / k) * (4.0 / 3.0 * std::numbers::pi * R * R * R) / phi;
    std::vector<v3> normals(n_contacts);
    splitmix rng{20240611};
    double sample_yield = 0, sample_viscous = 0;  // the sphere averages of this very sample
    for (auto& n : normals) {
        const double z = 2 * rng() - 1, a = 2 * std::numbers::pi * rng(), sxy = std::sqrt(1 - z * z);
        n = v3(sxy * std::cos(a), sxy * std::sin(a), z);
        const double w = std::abs(n[1]) * std::sqrt(1 - n[0] * n[0]);
        sample_yield += 3 * w;
        sample_viscous += 3 * w * w;
    }
    sample_yield /= double(n_contacts);
    sample_viscous /= double(n_contacts);

    auto sigma_xy = [&](const s::bingham& b, double rate) {
        const auto law = s::suspension_contact<s::bingham>::from_si(b, 1e-6);
        stress_sum sum;
        for (const auto& n : normals) sum.add(law.force(n, affine_slip(n, rate), R, 2 * film, 0.0, phi, k).force, n);
        return sum.xy / volume;
    };
    // m = 1e6 s: bonds that barely slip still reach the yield stress (deficit ~ ln(L)/L^2, L = m gammadot d/h)
    const double tau0 = 20.0, mu_p = 0.1, m = 1e6;
    const double yield_factor = sigma_xy(s::bingham::from_si(tau0, 0.0, m), gammadot) / tau0;
    const double viscous_factor = sigma_xy(s::bingham::from_si(0.0, mu_p, m), gammadot) / (mu_p * gammadot * d / h);
    MESSAGE("isotropic network, ", n_contacts, " contacts: apparent tau0 / tau0 = ", yield_factor,
            " (4/pi = ", 4 / std::numbers::pi, "), apparent mu / (mu_p d/h) = ", viscous_factor,
            " (4/5), i.e. mu_app = ", 2 * viscous_factor, " mu_p R/h");
    CHECK(rel(yield_factor, sample_yield) < 1e-10);
    CHECK(rel(viscous_factor, sample_viscous) < 1e-10);
    CHECK(std::abs(yield_factor - s::isotropic_network.yield) < 0.01);  // sampling error ~0.002
    CHECK(std::abs(viscous_factor - s::isotropic_network.viscous) < 0.01);

    // flow curve of the full law: a straight line, intercept yield_factor tau0, slope viscous_factor (d/h) mu_p
    const auto full = s::bingham::from_si(tau0, mu_p, m);
    std::vector<double> g, tau;
    for (double rate : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
        g.push_back(rate);
        tau.push_back(sigma_xy(full, rate));
    }
    double sg = 0, st = 0, sgg = 0, sgt = 0;
    const double nn = double(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
        sg += g[i];
        st += tau[i];
        sgg += g[i] * g[i];
        sgt += g[i] * tau[i];
    }
    const double slope = (nn * sgt - sg * st) / (nn * sgg - sg * sg), icpt = (st - slope * sg) / nn;
    double worst = 0;
    for (std::size_t i = 0; i < g.size(); ++i) worst = std::max(worst, std::abs(icpt + slope * g[i] - tau[i]) / tau[i]);
    MESSAGE("flow curve fit: tau0_app = ", icpt, " Pa, mu_app = ", slope, " Pa s, worst relative residual ", worst);
    CHECK(worst < 1e-10);
    CHECK(rel(icpt, yield_factor * tau0) < 1e-9);
    CHECK(rel(slope, viscous_factor * mu_p * d / h) < 1e-9);
}

TEST_CASE("the branch-free exponential of the regularisation against libm's exp and expm1") {
    // detail::exp_neg and one_minus_exp_over_x replace library calls in the vectorised loops
    double worst_exp = 0, worst_ratio = 0;
    for (double x = 1e-14; x < 2e3; x *= 1.013) {
        if (x < 700) worst_exp = std::max(worst_exp, rel(s::detail::exp_neg(x), std::exp(-x)));
        worst_ratio = std::max(worst_ratio, rel(s::detail::one_minus_exp_over_x(x), -std::expm1(-x) / x));
    }
    CHECK(worst_exp < 1e-15);    // a few ulp: range reduction by ln 2 (exact product) and a degree-13 series
    CHECK(worst_ratio < 2e-15);  // the cancellation above x = 0.1 costs at most a factor ~10
    CHECK(s::detail::exp_neg(0.0) == 1.0);
    CHECK(s::detail::one_minus_exp_over_x(0.0) == 1.0);
    CHECK(s::detail::one_minus_exp_over_x(1e6) * 1e6 == doctest::Approx(1.0).epsilon(1e-15));  // exp(-x) -> 0
    CHECK(std::abs(s::detail::one_minus_exp_over_x(0.05f) - float(-std::expm1(-0.05) / 0.05)) < 1e-7f);
}

TEST_CASE("Herschel-Bulkley with n = 1 is the Bingham law") {
    const auto b = s::bingham::from_si(12.0, 0.3, 0.2);
    const auto hb = s::herschel_bulkley::from_si(12.0, 0.3, 1.0, 0.2);
    for (double g : {-5.0, -1e-3, 0.0, 1e-9, 1e-3, 0.7, 3.0, 1e3}) {
        CHECK(std::abs(hb.stress(g) - b.stress(g)) <= 1e-15 * std::abs(b.stress(g)));  // relative, also at 0
        CHECK(hb.secant_viscosity(g) == doctest::Approx(b.secant_viscosity(g)).epsilon(1e-15).scale(0));
        CHECK(std::abs(hb.stress(float(g)) - b.stress(float(g))) <= 1e-6f * std::abs(b.stress(float(g))));
    }
    CHECK(hb.max_tangent_viscosity() == b.max_tangent_viscosity());
}

TEST_CASE("the resisting stress is bounded by tau0 at rest and by tau0 + mu_p gammadot in flow") {
    const double tau0 = 20.0, mu_p = 0.1, m = 0.5;
    const auto b = s::bingham::from_si(tau0, mu_p, m);
    CHECK(b.stress(0.0) == 0.0);
    CHECK(b.secant_viscosity(0.0) == doctest::Approx(mu_p + m * tau0).epsilon(1e-15).scale(0));  // the slope at rest
    const auto yield_only = s::bingham::from_si(tau0, 0.0, m);
    double last = 0;
    for (double g = 1e-12; g < 1e4; g *= 1.7) {
        const double t = b.stress(g);
        CHECK(t > last);                          // monotone
        CHECK(yield_only.stress(g) <= tau0);      // the yield part never exceeds tau0 ...
        if (m * g < 30) CHECK(yield_only.stress(g) < tau0);  // ... (equal only where it rounds to tau0)
        CHECK(t <= b.bingham_stress(g));          // below the unregularised Bingham line
        CHECK(b.stress(-g) == -t);                // opposes the motion
        CHECK(rel(b.secant_viscosity(g) * g, t) < 1e-14);
        CHECK(b.secant_viscosity(g) <= b.max_tangent_viscosity());
        last = t;
    }
    CHECK(b.stress(1e-9) < 1e-6 * tau0);        // at rest the regularised law resists only viscously
    CHECK(rel(b.stress(100.0), tau0 + 100 * mu_p) < 1e-15);  // m gammadot = 50: the Bingham line

    // regularisation_time: the yield term reaches 99 % of tau0 at gammadot_min
    const auto m99 = s::regularisation_time(2.0 / units::seconds, 0.99);
    const auto b99 = s::bingham::from_si(tau0, 0.0, units::si_value(m99));
    CHECK(rel(b99.stress(2.0), 0.99 * tau0) < 1e-14);

    // Herschel-Bulkley, shear thinning: bounded by tau0 + K gammadot^n, finite slope at rest
    const auto hb = s::herschel_bulkley::from_si(tau0, 0.8, 0.5, m);
    CHECK(hb.stress(0.0) == 0.0);
    CHECK(std::isfinite(hb.secant_viscosity(0.0)));
    CHECK(hb.secant_viscosity(0.0) == doctest::Approx(m * tau0 + 0.8 * std::sqrt(m)).epsilon(1e-14).scale(0));
    for (double g = 1e-12; g < 1e4; g *= 1.7) {
        CHECK(hb.stress(g) <= tau0 + 0.8 * std::sqrt(g) * (1 + 1e-15));
        CHECK(hb.secant_viscosity(g) <= hb.max_tangent_viscosity() * (1 + 1e-15));
    }
    CHECK(rel(hb.stress(1e3), tau0 + 0.8 * std::sqrt(1e3)) < 1e-14);
    // shear thickening: the slope bound needs the largest rate
    const auto thick = s::herschel_bulkley::from_si(tau0, 0.8, 1.5, m);
    for (double g = 1e-6; g <= 50.0; g *= 1.9) CHECK(thick.secant_viscosity(g) <= thick.max_tangent_viscosity(50.0));
}

TEST_CASE("eq. (4), the layer and the force direction") {
    const double r = 1e-3, phi = 0.55, k = 5.5, tau = 37.0;
    CHECK(rel(s::force_from_stress(tau, r, phi, k), 4 * std::numbers::pi * r * r * tau / (phi * k)) < 1e-15);
    CHECK(rel(s::stress_from_force(s::force_from_stress(tau, r, phi, k), r, phi, k), tau) < 1e-15);
    CHECK(s::rumpf_radius(r, r) == doctest::Approx(r).epsilon(1e-15).scale(0));
    CHECK(s::rumpf_radius(1e-3, 3e-3) == doctest::Approx(1.5e-3).epsilon(1e-15).scale(0));
    CHECK(s::layer_thickness(1e-4, 3e-5, 1e-6) == doctest::Approx(7e-5).epsilon(1e-14).scale(0));
    CHECK(s::layer_thickness(1e-4, 2e-4, 1e-6) == 1e-6);  // cores pressed through the layer: h_min

    const auto law = s::suspension_contact(s::bingham::from_si(20.0, 0.1, 1.0), 1e-6 * units::metres);
    const v3 n = v3(1, 2, 2) / 3.0;
    const v3 v(0.01, -0.02, 0.005);
    const auto res = law.force(n, v, r, 1e-4, 2e-5, phi, k);
    const v3 vt = v - dot(v, n) * n;
    const double hh = 1e-4 - 2e-5, g = vt.norm() / hh;
    CHECK(std::abs(dot(res.force, n)) < 1e-15 * res.force.norm());                   // tangential
    CHECK(dot(res.force, vt) < 0);                                                    // opposes the slip
    CHECK(rel(res.force.norm(), s::force_from_stress(20.0 * -std::expm1(-g) + 0.1 * g, r, phi, k)) < 1e-13);
    CHECK(rel(res.shear_rate, g) < 1e-14);
    CHECK(rel(res.damping * vt.norm(), res.force.norm()) < 1e-14);
    // a pure normal approach: no slip, no force (and no 0/0)
    const auto none = law.force(n, 0.3 * n, r, 1e-4, 2e-5, phi, k);
    CHECK(none.force.norm() < 1e-16);
    CHECK(std::isfinite(none.damping));
    // float and double agree
    const auto lf = law.force(n.cast<float>(), v.cast<float>(), float(r), 1e-4f, 2e-5f, float(phi), float(k));
    CHECK(rel(lf.force.cast<double>().norm(), res.force.norm()) < 1e-5);
    // the checked quantity overload gives the same
    const auto q = law.force(units::direction(units::xyz(n[0], n[1], n[2])),
                             units::xyz(v[0], v[1], v[2]) * units::metres_per_second, r * units::metres,
                             1e-4 * units::metres, 2e-5 * units::metres, phi, k);
    CHECK((q.si() - res.force.eigen()).norm() < 1e-15 * res.force.norm());
}

TEST_CASE("time step: explicit viscous relaxation of a pair decays at 0.9 dt_crit, grows at 1.1 dt_crit") {
    // Two particles m1, m2 sliding past each other: m* dv/dt = -c v. The explicit kick
    // v <- v + dt F/m (symplectic Euler; velocity Verlet kicks the same way) gives
    // v_rel <- (1 - dt c/m*) v_rel: 1 - 2 * 0.9 = -0.8 per step at 0.9 dt_crit, -1.2 at 1.1.
    const double m1 = 2e-6, m2 = 3e-6, ms = m1 * m2 / (m1 + m2), r = 1e-3, phi = 0.6, k = 6, h_min = 1e-5;
    const v3 n(0, 1, 0);
    auto relax = [&](const s::suspension_contact<s::bingham>& law, double dt, double v0, int steps,
                     std::vector<double>& history, std::vector<double>& energy) {
        // centre of mass at rest: the kinetic energy is that of the relative motion, m* v^2 / 2
        v3 v1(v0 * m2 / (m1 + m2), 0, 0), v2(-v0 * m1 / (m1 + m2), 0, 0);
        history = {v0};
        energy = {0.5 * m1 * v1.squaredNorm() + 0.5 * m2 * v2.squaredNorm()};
        for (int i = 0; i < steps; ++i) {
            const v3 f = law.force(n, v1 - v2, r, 0.0, 0.0, phi, k).force;  // layer squeezed to h_min
            v1 += dt / m1 * f;
            v2 -= dt / m2 * f;
            history.push_back(v1[0] - v2[0]);
            energy.push_back(0.5 * m1 * v1.squaredNorm() + 0.5 * m2 * v2.squaredNorm());
        }
    };
    std::vector<double> hist, en;

    SUBCASE("Newtonian layer (tau0 = 0): the closed-form factors -0.8 and -1.2") {
        const auto law = s::suspension_contact<s::bingham>::from_si(s::bingham::from_si(0.0, 0.1, 1.0), h_min);
        const double c = s::rumpf_area(r, phi, k) * 0.1 / h_min;
        const double dt = law.critical_time_step({.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k});
        CHECK(rel(dt, 2 * ms / c) < 1e-14);
        relax(law, 0.9 * dt, 1e-3, 200, hist, en);
        for (std::size_t i = 1; i < hist.size(); ++i) {
            CHECK(std::abs(hist[i]) < std::abs(hist[i - 1]));
            CHECK(en[i] <= en[i - 1]);  // no energy created
        }
        CHECK(rel(hist[10], 1e-3 * std::pow(-0.8, 10)) < 1e-10);
        CHECK(std::abs(hist.back()) < 1e-15);
        relax(law, 1.1 * dt, 1e-3, 50, hist, en);
        CHECK(rel(hist[10], 1e-3 * std::pow(-1.2, 10)) < 1e-10);
        CHECK(std::abs(hist.back()) > 1e3 * 1e-3);
    }
    SUBCASE("regularised Bingham layer: the bound includes m tau0") {
        const auto b = s::bingham::from_si(20.0, 0.1, 0.05);
        const auto law = s::suspension_contact<s::bingham>::from_si(b, h_min);
        const double dt = law.critical_time_step({.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k});
        CHECK(rel(dt, 2 * ms * h_min / (s::rumpf_area(r, phi, k) * (0.1 + 0.05 * 20.0))) < 1e-14);
        for (double v0 : {1e-8, 1e-3, 1.0}) {  // at rest (stiffest), partly yielded, flowing
            relax(law, 0.9 * dt, v0, 400, hist, en);
            for (std::size_t i = 1; i < hist.size(); ++i) {
                CHECK(std::abs(hist[i]) <= std::abs(hist[i - 1]));
                // once the slip has gone, what is left is the round-off of the centre-of-mass energy
                CHECK(en[i] <= en[i - 1] + 1e-15 * en[0]);
            }
            CHECK(std::abs(hist.back()) < 1e-12 * v0);
        }
        // above the limit, a pair near rest is driven away from rest, alternating in sign
        relax(law, 1.1 * dt, 1e-8, 60, hist, en);
        CHECK(std::abs(hist.back()) > 100 * 1e-8);
        for (std::size_t i = 1; i < hist.size(); ++i) CHECK(hist[i] * hist[i - 1] < 0);
    }
    SUBCASE("many contacts and rotation tighten the limit as documented") {
        const auto law = s::suspension_contact<s::bingham>::from_si(s::bingham::from_si(20.0, 0.1, 0.05), h_min);
        const double one = law.critical_time_step({.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k});
        const double six = law.critical_time_step(
            {.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k, .contacts = 6});
        CHECK(rel(six, one / 6) < 1e-14);
        CHECK(rel(s::tangential_effective_mass(ms), 2.0 / 7.0 * ms) < 1e-15);
        CHECK(law.critical_time_step({.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k}) ==
              s::critical_time_step(law.rheology, h_min, {.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k}));
        // no viscous stiffness at all: no limit
        const auto none = s::suspension_contact<s::bingham>::from_si(s::bingham::from_si(0.0, 0.0, 1.0), h_min);
        CHECK(std::isinf(none.critical_time_step({.effective_mass = ms, .radius = r, .phi_min = phi, .k_min = k})));
    }
}

TEST_CASE("composition law: cement paste exponential in w/c (illustrative numbers)") {
    const s::exponential_water_cement law;
    const auto at = law(0.45);
    CHECK(at.tau0 == 20.0);  // the anchor: liquid.hpp's cement paste
    CHECK(at.mu_p == 0.1);
    CHECK(rel(law(0.30).tau0, 20.0 * std::exp(1.5)) < 1e-14);   // 89.6 Pa
    CHECK(rel(law(0.75).tau0, 20.0 * std::exp(-3.0)) < 1e-14);  // 1.0 Pa
    CHECK(rel(law(0.30).mu_p, 0.1 * std::exp(1.2)) < 1e-14);
    CHECK(law(0.5).tau0 < law(0.4).tau0);
    CHECK(law.in_range(0.45));
    CHECK_FALSE(law.in_range(1.2));

    // w/c from the liquid's volume fractions (water 998, cement 3150 kg/m^3): a 0.45 paste
    const double vw_over_vc = 0.45 * 3150.0 / 998.0, fc = 1 / (1 + vw_over_vc), fw = 1 - fc;
    CHECK(rel(s::water_cement_ratio(fw, fc), 0.45) < 1e-14);

    const auto b = s::bingham_at(law, 0.45, 0.1 * units::seconds);
    CHECK(b.tau0 == 20.0);
    CHECK(b.mu_p == 0.1);
    CHECK(b.m == 0.1);
    // any callable is a law
    const auto lin = [](double x) { return s::bingham_parameters{10.0 * x, 0.01}; };
    CHECK(s::bingham_at(lin, 2.0, 1.0 * units::seconds).tau0 == 20.0);
    // the library's cement-paste liquid type gives the same Bingham parameters
    const auto paste = s::bingham::make(liquid::cement_paste_type(), 0.1 * units::seconds);
    CHECK(paste.tau0 == 20.0);
    CHECK(paste.mu_p == doctest::Approx(0.1).epsilon(1e-15).scale(0));
    // quantities at the API
    const auto q = s::bingham::make(20.0 * units::pascals, 0.1 * units::pascal_seconds, 0.5 * units::seconds);
    CHECK(q.tau0 == 20.0);
    CHECK(q.m == 0.5);
}

TEST_CASE("calibration: contact parameters for a wanted macroscopic flow curve") {
    const s::bingham_parameters want{25.0, 0.8};
    for (auto f : {s::simple_cubic_network, s::isotropic_network}) {
        const auto c = s::contact_parameters_for(want, f, d, h);
        const auto back = s::apparent_flow_curve(c, f, d, h);
        CHECK(rel(back.tau0, want.tau0) < 1e-15);
        CHECK(rel(back.mu_p, want.mu_p) < 1e-15);
    }
    CHECK(s::isotropic_network.yield == doctest::Approx(1.2732395447).epsilon(1e-10).scale(0));
}

TEST_CASE("bad input: errors name the parameter and its value") {
    check_error([] { s::bingham::from_si(-1.0, 0.1, 1.0); }, "tau0", -1.0);
    check_error([] { s::bingham::from_si(1.0, -0.5, 1.0); }, "mu_p", -0.5);
    check_error([] { s::bingham::from_si(1.0, 0.1, 0.0); }, "m (regularisation time)", 0.0);
    check_error([] { s::bingham::make(-3.0 * units::pascals, 0.1 * units::pascal_seconds, 1.0 * units::seconds); },
                "tau0", -3.0);
    check_error([] { s::herschel_bulkley::from_si(-2.0, 1.0, 0.5, 1.0); }, "tau0", -2.0);
    check_error([] { s::herschel_bulkley::from_si(1.0, -2.0, 0.5, 1.0); }, "K", -2.0);
    check_error([] { s::herschel_bulkley::from_si(1.0, 1.0, 0.0, 1.0); }, "n", 0.0);
    check_error([] { s::herschel_bulkley::from_si(1.0, 1.0, -1.0, 1.0); }, "n", -1.0);

    const auto b = s::bingham::from_si(20.0, 0.1, 1.0);
    check_error([&] { s::suspension_contact<s::bingham>::from_si(b, 0.0); }, "h_min", 0.0);
    check_error([&] { s::suspension_contact(b, -1e-6 * units::metres); }, "h_min", -1e-6);

    const auto law = s::suspension_contact(b, 1e-6 * units::metres);
    auto checked = [&](double phi, double k) {
        (void)law.force(units::direction(units::xyz(0, 1, 0)), units::xyz(1e-3, 0, 0) * units::metres_per_second,
                        1e-3 * units::metres, 1e-4 * units::metres, 0.0 * units::metres, phi, k);
    };
    check_error([&] { checked(0.0, 6.0); }, "phi", 0.0);
    check_error([&] { checked(1.5, 6.0); }, "phi", 1.5);
    check_error([&] { checked(-0.2, 6.0); }, "phi", -0.2);
    check_error([&] { checked(0.6, 0.0); }, "k", 0.0);
    check_error([&] { checked(0.6, -3.0); }, "k", -3.0);
    CHECK_NOTHROW(checked(1.0, 6.0));  // phi = 1 is accepted
    check_error([&] {
        (void)law.force(units::direction(units::xyz(0, 2, 0)), units::xyz(1e-3, 0, 0) * units::metres_per_second,
                        1e-3 * units::metres, 1e-4 * units::metres, 0.0 * units::metres, 0.6, 6.0);
    }, "|normal|", 2.0);

    const s::step_bounds ok{.effective_mass = 1e-6, .radius = 1e-3, .phi_min = 0.6, .k_min = 6};
    check_error([&] { auto bb = ok; bb.phi_min = 1.5; (void)law.critical_time_step(bb); }, "phi", 1.5);
    check_error([&] { auto bb = ok; bb.k_min = 0; (void)law.critical_time_step(bb); }, "k", 0.0);
    check_error([&] { auto bb = ok; bb.effective_mass = -1; (void)law.critical_time_step(bb); }, "effective_mass", -1.0);
    check_error([&] { auto bb = ok; bb.contacts = 0.5; (void)law.critical_time_step(bb); }, "contacts", 0.5);
    check_error([&] { (void)s::critical_time_step(b, 0.0, ok); }, "h_min", 0.0);
    const auto thick = s::herschel_bulkley::from_si(1.0, 1.0, 1.5, 1.0);
    check_error([&] { (void)s::critical_time_step(thick, 1e-6, ok); }, "gammadot_max", 0.0);

    check_error([] { (void)s::regularisation_time(0.0 / units::seconds); }, "gammadot_min", 0.0);
    const auto negative = [](double) { return s::bingham_parameters{-4.0, 0.1}; };
    try {
        (void)s::bingham_at(negative, 0.45, 1.0 * units::seconds);
        FAIL("no error for a negative tau0 from a composition law");
    } catch (const invalid_parameter& e) {
        CHECK(e.value() == -4.0);
        CHECK(e.parameter().find("tau0") == 0);
        CHECK(e.parameter().find("0.45") != std::string::npos);
    }
}
