// Contact laws against analytic results: Chung & Ooi (2011, Granular Matter 13:643-656)
// benchmark tests 1-6, restitution of both laws, gross-sliding relations, rolling resistance.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>
#include <wetdem/analysis/impact.hpp>
#include <wetdem/wetdem.hpp>

using namespace wetdem;
using analysis::impact_setup;
using analysis::run_impact;

namespace {
using HM = contact::hertz_mindlin<>;
using LS = contact::linear_spring_dashpot<>;
using HMR = contact::hertz_mindlin<contact::rolling::epsd>;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Chung & Ooi material sets (their Table 1 / the Yade and LIGGGHTS ports of the tests).
struct mat {
    const char* name;
    double E, nu, rho;
};
const mat glass{"glass", 4.8e10, 0.20, 2800}, limestone{"limestone", 2.0e10, 0.25, 2500};
const mat al_alloy{"aluminium alloy", 7.0e10, 0.30, 2699}, mg_alloy{"magnesium alloy", 4.0e10, 0.35, 1800};
const mat alumina{"aluminium oxide", 3.8e11, 0.23, 4000}, cast_iron{"cast iron", 1.0e11, 0.25, 7000};

impact_setup base(const mat& m, double r1) {
    impact_setup s;
    s.r1 = r1;
    s.youngs = m.E;
    s.poisson = m.nu;
    s.density = m.rho;
    return s;
}

void check_hertz(const impact_setup& s, const analysis::impact_result& r) {
    const auto p = analysis::pair_of(s);
    const auto a = analysis::hertz_elastic_impact(p.m_eff, p.r_eff, p.e_star, s.vn);
    CHECK(rel(r.max_overlap, a.max_overlap) < 0.005);
    CHECK(rel(r.max_normal_force, a.max_force) < 0.005);
    CHECK(rel(r.contact_duration, a.duration) < 0.005);
    CHECK(rel(r.restitution, 1.0) < 1e-3);
}
}  // namespace

TEST_CASE("Chung-Ooi test 1: elastic normal impact of two identical spheres (Hertz, dt = Tc/50)") {
    for (const mat& m : {glass, limestone}) {
        CAPTURE(m.name);
        impact_setup s = base(m, 0.010);
        s.r2 = 0.010;
        s.vn = 20.0;  // 10 m/s each, towards each other
        const auto r = run_impact<HM>(s);
        check_hertz(s, r);
        CHECK(r.steps < 120);  // dt really is Tc/50
    }
}

TEST_CASE("Chung-Ooi test 2: elastic normal impact of a sphere on a rigid plane (Hertz, dt = Tc/50)") {
    for (const mat& m : {al_alloy, mg_alloy}) {
        CAPTURE(m.name);
        impact_setup s = base(m, 0.10);
        s.vn = 0.2;
        s.wall_youngs = 1000 * m.E;  // rigid plane: 1000 times stiffer, as in the benchmark ports
        check_hertz(s, run_impact<HM>(s));
        s.wall_youngs.reset();  // the CLI's default: a wall of the particle's own material
        check_hertz(s, run_impact<HM>(s));
    }
}

TEST_CASE("Chung-Ooi test 3: requested vs measured restitution, both laws, e in [0.1, 0.95]") {
    // The Tsuji damping of the Hertz law is singular at first touch and the linear dashpot jumps
    // at touch and release, so a single impact depends on where in a step the surfaces meet
    // (docs/validation.md). Every phase is within 1 % at dt = Tc/400; the phase average (what a
    // bed of particles sees) is within 1 % already at the default dt = Tc/50.
    const std::vector<double> es{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
    const std::vector<double> phases{0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875};
    for (const mat& m : {alumina, cast_iron}) {
        impact_setup s = base(m, 0.0025);
        s.vn = 3.9;
        s.wall_youngs = 1000 * m.E;
        const auto p = analysis::pair_of(s);
        const double tc_hertz = analysis::hertz_elastic_impact(p.m_eff, p.r_eff, p.e_star, s.vn).duration;
        const double k = 1.0e7;
        const double tc_linear = M_PI * std::sqrt(p.m_eff / k);
        for (double e : es) {
            CAPTURE(m.name);
            CAPTURE(e);
            s.restitution = e;
            for (int law = 0; law < 2; ++law) {
                CAPTURE(law);
                s.stiffness = law ? std::optional<double>(k) : std::nullopt;
                const double tc = law ? tc_linear : tc_hertz;
                double mean = 0;
                for (double ph : phases) {
                    s.phase = ph;
                    s.dt = tc / 400;
                    const double fine = law ? run_impact<LS>(s).restitution : run_impact<HM>(s).restitution;
                    CHECK(rel(fine, e) < 0.01);
                    s.dt = tc / 50;
                    mean += (law ? run_impact<LS>(s).restitution : run_impact<HM>(s).restitution) / double(phases.size());
                }
                CHECK(rel(mean, e) < 0.01);
            }
        }
    }
}

TEST_CASE("restitution is independent of impact speed (Hertz/Tsuji) and of the spring constant (linear)") {
    impact_setup s = base(alumina, 0.0025);
    s.restitution = 0.5;
    s.dt.reset();
    std::vector<double> measured;
    for (double v : {0.1, 1.0, 10.0}) {
        s.vn = v;
        measured.push_back(run_impact<HM>(s).restitution);
    }
    CHECK(std::abs(measured[0] - measured[2]) < 0.01);
    s.vn = 1.0;
    for (double k : {1e5, 1e7}) {
        s.stiffness = k;
        CHECK(rel(run_impact<LS>(s).restitution, 0.5) < 0.02);
    }
}

namespace {
// Gross sliding of a solid sphere on a plane (rigid-body impulse theory): the normal impulse is
// (1 + e) m vn, the friction impulse mu (1 + e) m vn opposes the slip for the whole contact when
// the slip does not reverse, i.e. when |vt + omega r| > (7/2) mu (1 + e) vn.
struct sliding {
    double vt, omega;
};
sliding gross_sliding(double vn, double vt, double omega, double r, double mu, double e) {
    const double slip = vt + omega * r;
    const double dir = slip > 0 ? 1.0 : -1.0;
    const double jt = mu * (1 + e) * vn;
    return {vt - dir * jt, omega - dir * 2.5 * jt / r};
}
bool slides(double vn, double vt, double omega, double r, double mu, double e) {
    return std::abs(vt + omega * r) > 3.5 * mu * (1 + e) * vn;
}
}  // namespace

TEST_CASE("Chung-Ooi test 4: oblique impact, constant resultant velocity, incident angle 5..85 deg") {
    // Aluminium oxide, R = 2.5 mm, |v| = 3.9 m/s, mu = 0.092, e = 0.98 (Hertz-Mindlin).
    impact_setup s = base(alumina, 0.0025);
    s.wall_youngs = 1000 * alumina.E;
    s.restitution = 0.98;
    s.friction = 0.092;
    std::vector<double> omega, patch_angle, vt_ratio;
    std::vector<double> angles;
    for (double deg = 5; deg <= 85; deg += 5) angles.push_back(deg);
    for (double deg : angles) {
        CAPTURE(deg);
        const double th = deg * M_PI / 180;
        s.vn = 3.9 * std::cos(th);
        s.vt = 3.9 * std::sin(th);
        const auto r = run_impact<HM>(s);
        omega.push_back(r.rebound_omega);
        vt_ratio.push_back(r.rebound_vt / s.vt);
        patch_angle.push_back(std::atan((r.rebound_vt + s.r1 * r.rebound_omega) / r.rebound_vn) * 180 / M_PI);
        if (slides(s.vn, s.vt, 0, s.r1, s.friction, r.restitution) && deg >= 35) {
            const auto g = gross_sliding(s.vn, s.vt, 0, s.r1, s.friction, r.restitution);
            CHECK(rel(r.rebound_vt, g.vt) < 0.01);
            CHECK(rel(r.rebound_omega, g.omega) < 0.01);
        }
    }
    // Published trends in the no-slip regime (Chung & Ooi Fig. 9-11; Maw et al. 1976):
    // the spin grows with the incident angle up to the transition to gross sliding
    // (tan theta = 3.5 mu (1 + e) -> 32.5 deg) and falls along the sliding line after it;
    const std::size_t peak = std::size_t(std::max_element(omega.begin(), omega.end(),
                                                          [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                                         omega.begin());
    CHECK(angles[peak] >= 25);
    CHECK(angles[peak] <= 35);
    for (std::size_t i = 1; i <= peak; ++i) CHECK(std::abs(omega[i]) > std::abs(omega[i - 1]));
    // tangential compliance reverses the contact-patch rebound direction below the transition,
    for (std::size_t i = 0; i < angles.size(); ++i)
        if (angles[i] >= 15 && angles[i] <= 25) CHECK(patch_angle[i] < 0);
    // and the tangential restitution dips below the sliding value there (minimum near 0.6).
    const double vt_min = *std::min_element(vt_ratio.begin(), vt_ratio.end());
    CHECK(vt_min > 0.5);
    CHECK(vt_min < 0.7);
    CHECK(vt_ratio.front() > 0.9);
}

TEST_CASE("Chung-Ooi test 5: constant normal velocity, different tangential velocities") {
    // Steel and polyethylene, R = 10 um, vn = 5 m/s, mu = 0.3, e = 1 (elastic); both laws.
    // Gross sliding needs vt > 3.5 mu (1 + e) vn = 10.5 m/s. The spin is compared with the
    // rigid-body value, whose lever arm R exceeds the contact's (R - overlap) by at most
    // delta_max / R (analytic for both laws): that is the accepted deviation beyond 1 %.
    const mat steel{"steel", 2.08e11, 0.30, 7850}, pe{"polyethylene", 1.0e9, 0.40, 1400};
    for (const mat& m : {steel, pe}) {
        CAPTURE(m.name);
        impact_setup s = base(m, 1e-5);
        s.vn = 5.0;
        s.friction = 0.3;
        s.restitution = 1.0;
        const auto p = analysis::pair_of(s);
        const double dmax_hertz = analysis::hertz_elastic_impact(p.m_eff, p.r_eff, p.e_star, s.vn).max_overlap;
        const double k_lin = 4.0 / 3.0 * p.e_star * std::sqrt(p.r_eff * dmax_hertz);  // Hertz secant stiffness
        const double dmax_lin = s.vn * std::sqrt(p.m_eff / k_lin);
        for (double vt : {12.0, 20.0, 40.0, 70.0}) {
            CAPTURE(vt);
            s.vt = vt;
            const auto g = gross_sliding(s.vn, vt, 0, s.r1, s.friction, 1.0);
            s.stiffness.reset();
            const auto h = run_impact<HM>(s);
            CHECK(rel(h.rebound_vt, g.vt) < 0.01);
            CHECK(rel(h.rebound_omega, g.omega) < 0.01 + dmax_hertz / s.r1);
            CHECK(std::abs(h.rebound_omega) <= std::abs(g.omega) * 1.001);  // the shorter lever only lowers it
            s.stiffness = k_lin;
            const auto l = run_impact<LS>(s);
            CHECK(rel(l.rebound_vt, g.vt) < 0.01);
            CHECK(rel(l.rebound_omega, g.omega) < 0.01 + dmax_lin / s.r1);
        }
        // below the sliding limit the slip stops during the contact: less spin than sliding gives
        s.stiffness.reset();
        s.vt = 2.0;
        const auto h = run_impact<HM>(s);
        CHECK(std::abs(h.rebound_omega) < std::abs(gross_sliding(s.vn, s.vt, 0, s.r1, 0.3, 1.0).omega));
    }
}

TEST_CASE("Chung-Ooi test 6: constant normal velocity, different initial spins") {
    // Aluminium alloy sphere, R = 0.1 m, vn = 0.2 m/s, vt = 0, omega0 in [0.175, 21] rad/s,
    // mu = 0.4, e = 0.5: sliding throughout above omega0 R = 3.5 mu (1 + e) vn (4.2 rad/s).
    impact_setup s = base({"aluminium alloy", 7.0e10, 0.33, 2700}, 0.1);
    s.vn = 0.2;
    s.friction = 0.4;
    s.restitution = 0.5;
    for (double w0 : {6.0, 10.0, 15.0, 21.0}) {
        CAPTURE(w0);
        s.omega = w0;
        const auto r = run_impact<HM>(s);
        const auto g = gross_sliding(s.vn, 0, w0, s.r1, s.friction, r.restitution);
        CHECK(rel(r.rebound_vt, g.vt) < 0.01);
        CHECK(rel(r.rebound_omega, g.omega) < 0.01);
    }
    // no-slip regime: the spin is braked by less than sliding would, the friction impulse stays
    // within mu (1 + e) m vn, and the angular momentum about the contact point is conserved
    // (the normal force passes through the centre): vt' = (2/5) R (omega' - omega0).
    for (double w0 : {0.175, 1.0, 3.0}) {
        CAPTURE(w0);
        s.omega = w0;
        const auto r = run_impact<HM>(s);
        CHECK(r.rebound_omega > gross_sliding(s.vn, 0, w0, s.r1, s.friction, r.restitution).omega);
        CHECK(std::abs(r.rebound_vt) <= s.friction * (1 + r.restitution) * s.vn * 1.001);
        CHECK(r.rebound_vt * w0 < 0);  // friction opposes the contact point's slip (+y for +z spin)
        CHECK(std::abs(r.rebound_vt - 0.4 * s.r1 * (r.rebound_omega - w0)) < 0.01 * std::abs(r.rebound_vt));
    }
}

TEST_CASE("float precision reproduces the double-precision impact") {
    impact_setup s = base(glass, 0.01);
    s.vn = 2.0;
    s.restitution = 0.6;
    const auto d = run_impact<HM, double>(s);
    const auto f = run_impact<HM, float>(s);
    CHECK(rel(f.contact_duration, d.contact_duration) < 1e-3);
    CHECK(rel(f.max_normal_force, d.max_normal_force) < 1e-3);
    CHECK(rel(f.restitution, d.restitution) < 1e-3);
}

TEST_CASE("integrator order: energy error second order for velocity Verlet, first for symplectic Euler") {
    // An elastic sphere bouncing on a floor under gravity: the largest deviation of the total
    // energy (kinetic + gravitational + Hertz elastic) over the bounce, at two time steps. Both
    // move the particle identically (symplectic Euler is leapfrog); its velocity is the mid-step
    // one, so the energy it reports is off by O(dt).
    namespace u = wetdem::units;
    auto drift = [](auto integ, double dt) {
        using I = decltype(integ);
        scene<contact::hertz, I, neighbour::brute_force> sc;
        const auto m = sc.add_material({2500.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3, "glass"});
        sc.set_default_interaction({.restitution = 1.0, .friction = 0.0});
        sc.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m);
        sc.add_particle({u::xyz(0, 0, 1.2e-3) * u::metres, 1e-3 * u::metres, m});
        sc.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
        sc.set_time_step(dt * u::seconds);
        sc.prepare();
        auto energy = [&] { return (sc.kinetic_energy() + sc.potential_energy() + sc.elastic_energy()).value(); };
        const double e0 = energy();
        double worst = 0;
        while (sc.time() < 0.03) {
            sc.step();
            worst = std::max(worst, std::abs(energy() - e0));
        }
        return worst;
    };
    const double dt = 2e-6;
    const double vv1 = drift(integrate::velocity_verlet<>{}, dt), vv2 = drift(integrate::velocity_verlet<>{}, dt / 4);
    const double se1 = drift(integrate::symplectic_euler<>{}, dt), se2 = drift(integrate::symplectic_euler<>{}, dt / 4);
    MESSAGE("energy error VV " << vv1 << " -> " << vv2 << ", SE " << se1 << " -> " << se2);
    CHECK(vv1 / vv2 > 10.0);  // 16 for second order over a factor 4 in dt
    CHECK(vv1 / vv2 < 25.0);
    CHECK(se1 / se2 > 3.0);   // 4 for first order
    CHECK(se1 / se2 < 6.0);
    CHECK(vv2 < se2);
}

TEST_CASE("rolling resistance: a rolling sphere stops after 7 v0^2 / (10 mu_r g)") {
    // EPSD rolling torque saturates at mu_r R* F_n; for a sphere rolling without slip the
    // deceleration is (5/7) mu_r g (torque balance about the contact point).
    namespace u = wetdem::units;
    scene<HMR, integrate::velocity_verlet<>, neighbour::brute_force> sc;
    const auto m = sc.add_material({2500.0 * u::kilograms_per_cubic_metre, 1e8 * u::pascals, 0.3, "glass"});
    const double mu_r = 0.05, v0 = 0.1, r = 0.005, g = 9.81;
    sc.set_default_interaction({.restitution = 0.3, .friction = 0.8, .rolling_friction = mu_r});
    sc.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 0, 1)}, m);
    // start at rest in contact (settled overlap), rolling: omega = v / r about -y for +x motion
    const double mass = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
    const double e_star = 1e8 / (2 * (1 - 0.09));
    const double d = std::pow(mass * g / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
    sc.add_particle({u::xyz(0, 0, r - d) * u::metres, r * u::metres, m, u::xyz(v0, 0, 0) * u::metres_per_second,
                     u::xyz(0, v0 / (r - d), 0) * u::radians_per_second});
    sc.set_gravity(u::xyz(0, 0, -g) * u::metres_per_second_squared);
    sc.set_time_step(2e-6 * u::seconds);
    const auto& x = sc.particles().column<field::position>();
    const auto& v = sc.particles().column<field::velocity>();
    std::size_t guard = 0;
    while (v[0][0] > 1e-4 * v0 && guard++ < 5000000) sc.step();
    const double expected = 7 * v0 * v0 / (10 * mu_r * g);
    CHECK(rel(double(x[0][0]), expected) < 0.03);
}

TEST_CASE("Hertz damping factor reproduces the requested restitution of the clipped contact") {
    for (double e : {0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
        CAPTURE(e);
        const double a = contact::hertz_damping_factor(e);
        // independent check: plain RK4 at a 16x finer step, no extrapolation; that reference
        // converges as h^(5/4) and is itself within about 6e-7 of the limit at e = 0.05
        CHECK(rel(contact::hertz_restitution_rk4(a, 2.5e-5), e) < 1e-6);
    }
    CHECK(contact::hertz_damping_factor(1.0) == 0.0);
    // linear law closed form: zeta = -ln e / sqrt(pi^2 + ln^2 e)
    CHECK(rel(contact::linear_damping_ratio(0.5), 0.6931471805599453 / std::sqrt(M_PI * M_PI + 0.4804530139182014)) < 1e-14);
}
