// One binary or wall impact, measured the way Chung & Ooi (2011, Granular Matter 13:643) report
// their benchmark tests: contact duration, maximum overlap and normal force, normal restitution,
// rebound tangential velocity and spin.
//
// Set-up: particle 1 approaches along +x with normal speed vn, tangential speed vt along +y and
// spin omega about +z (the axis that couples with vt: its contact point moves at vt + omega r1).
// Its partner is particle 2 at rest (radius r2) or a plane wall normal to x. Rebound values are
// relative to the partner: rebound_vn is the separation speed, rebound_vt the tangential centre
// velocity, rebound_omega the spin of particle 1 about +z.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "../core/scene.hpp"
#include "../neighbour/brute_force.hpp"

namespace wetdem::analysis {

struct impact_setup {
    double r1 = 0.01;
    std::optional<double> r2{};  ///< empty: a wall
    double density = 2500, youngs = 1e9, poisson = 0.3;
    std::optional<double> wall_youngs{}, wall_poisson{};  ///< default: the particle's
    double restitution = 1.0, friction = 0.0, rolling_friction = 0.0;
    std::optional<double> stiffness{};  ///< linear law: k_n (N/m)
    double vn = 1.0, vt = 0.0, omega = 0.0;
    std::optional<double> dt{};  ///< default: analytic contact duration / 50
    double phase = 0.5;          ///< where in a step the surfaces first touch, [0, 1)
    bool allow_unstable = false;
};

struct impact_result {
    double contact_duration = 0, max_overlap = 0, max_normal_force = 0, restitution = 0;
    double rebound_vn = 0, rebound_vt = 0, rebound_omega = 0;
    double dt = 0;
    std::size_t steps = 0;
};

/// Elastic Hertz impact, analytic (Hertz 1882; e.g. Johnson, Contact Mechanics, 11.1).
struct hertz_analytic {
    double max_overlap, max_force, duration;
};
inline hertz_analytic hertz_elastic_impact(double m_eff, double r_eff, double e_star, double v) {
    const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
    return {dmax, 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(dmax, 1.5), 2.943275 * dmax / v};
}

/// Effective mass, radius and modulus of a set-up.
struct impact_pair {
    double m_eff, r_eff, e_star, g_star, m1;
};
inline impact_pair pair_of(const impact_setup& s) {
    const double pi = 3.14159265358979323846;
    const double m1 = s.density * 4.0 / 3.0 * pi * s.r1 * s.r1 * s.r1;
    const material_si a = validate(material{units::mass_density::from_value(s.density),
                                            units::pressure::from_value(s.youngs), s.poisson, ""});
    material_si b = a;
    double m_eff = m1, r_eff = s.r1;
    if (s.r2) {
        const double m2 = s.density * 4.0 / 3.0 * pi * *s.r2 * *s.r2 * *s.r2;
        m_eff = m1 * m2 / (m1 + m2);
        r_eff = s.r1 * *s.r2 / (s.r1 + *s.r2);
    } else {
        b = validate(material{units::mass_density::from_value(s.density),
                              units::pressure::from_value(s.wall_youngs.value_or(s.youngs)),
                              s.wall_poisson.value_or(s.poisson), ""});
    }
    const pair_elastic pe = effective(a, b);
    return {m_eff, r_eff, pe.e_star, pe.g_star, m1};
}

/// Runs the impact in a scene with the given law, precision and integrator.
template <class Law, class Real = double, class Integrator = integrate::velocity_verlet<>>
impact_result run_impact(const impact_setup& s) {
    using scene_t = scene<precision<Real>, Law, Integrator, neighbour::brute_force>;
    namespace u = wetdem::units;
    scene_t sc;
    const auto mp = sc.add_material({u::mass_density::from_value(s.density), u::pressure::from_value(s.youngs),
                                     s.poisson, "particle"});
    interaction p;
    p.restitution = s.restitution;
    p.friction = s.friction;
    p.rolling_friction = s.rolling_friction;
    if (s.stiffness) p.normal_stiffness = u::spring_stiffness(u::quantity<u::si::surface_tension>::from_value(*s.stiffness));
    sc.set_interaction(mp, mp, p);

    const impact_pair ip = pair_of(s);
    double dt = 0;
    if (s.dt) {
        dt = check::positive("dt", *s.dt);
    } else if (s.stiffness) {
        dt = 3.14159265358979323846 * std::sqrt(ip.m_eff / *s.stiffness) / 50.0;
    } else {
        dt = hertz_elastic_impact(ip.m_eff, ip.r_eff, ip.e_star, s.vn).duration / 50.0;
    }
    check::positive("vn", s.vn);
    if (!(s.phase >= 0 && s.phase < 1)) throw invalid_parameter("phase", s.phase, "[0, 1)");
    const double gap = (3.0 + s.phase) * s.vn * dt;
    sc.add_particle({u::xyz(-(s.r1 + gap), 0, 0) * u::metres, u::length::from_value(s.r1), mp,
                     u::xyz(s.vn, s.vt, 0) * u::metres_per_second,
                     u::xyz(0, 0, s.omega) * u::radians_per_second});
    if (s.r2) {
        sc.add_particle({u::xyz(*s.r2, 0, 0) * u::metres, u::length::from_value(check::positive("r2", *s.r2)), mp});
    } else {
        const auto mw = sc.add_material({u::mass_density::from_value(s.density),
                                         u::pressure::from_value(s.wall_youngs.value_or(s.youngs)),
                                         s.wall_poisson.value_or(s.poisson), "wall"});
        sc.set_interaction(mp, mw, p);
        sc.add_wall(geometry::plane{u::xyz(0, 0, 0) * u::metres, u::xyz(-1, 0, 0)}, mw);
    }
    sc.set_time_step(u::time::from_value(dt), s.allow_unstable ? time_step_check::allow_unstable : time_step_check::enforce);

    const auto& x = sc.particles().template column<field::position>();
    const auto& v = sc.particles().template column<field::velocity>();
    const auto& f = sc.particles().template column<field::force>();
    auto overlap = [&]() {
        if (s.r2) return s.r1 + *s.r2 - double((x[0] - x[1]).norm());
        return s.r1 + double(x[0][0]);  // wall at x = 0, particle on the -x side
    };
    impact_result res;
    res.dt = dt;
    double prev_ov = overlap(), prev_t = 0;
    double t_start = -1, t_end = -1;
    // keep three consecutive samples for the parabolic refinement of the maxima
    double ov_m2 = 0, ov_m1 = 0, f_m2 = 0, f_m1 = 0;
    double best_ov = 0, best_f = 0;
    auto parabolic_peak = [](double a, double b, double c) {  // samples at -1, 0, +1; peak value
        const double den = a - 2 * b + c;
        if (den >= 0) return b;
        const double off = 0.5 * (a - c) / den;
        return b - 0.25 * (a - c) * off;
    };
    const std::size_t limit = std::size_t(1e7);
    for (std::size_t it = 0; it < limit; ++it) {
        sc.step();
        const double ov = overlap(), t = sc.time();
        const double fn = std::abs(double(f[0][0]));  // normal along x
        if (t_start < 0 && ov > 0) t_start = prev_t + (t - prev_t) * (0 - prev_ov) / (ov - prev_ov);
        if (t_start >= 0) {
            if (ov_m1 > best_ov && ov_m1 >= ov_m2 && ov_m1 >= ov) best_ov = std::max(best_ov, parabolic_peak(ov_m2, ov_m1, ov));
            if (f_m1 > best_f && f_m1 >= f_m2 && f_m1 >= fn) best_f = std::max(best_f, parabolic_peak(f_m2, f_m1, fn));
            best_ov = std::max(best_ov, ov);
            best_f = std::max(best_f, fn);
        }
        ov_m2 = ov_m1;
        ov_m1 = ov;
        f_m2 = f_m1;
        f_m1 = fn;
        if (t_start >= 0 && ov <= 0) {
            t_end = prev_t + (t - prev_t) * (prev_ov - 0) / (prev_ov - ov);
            res.steps = sc.steps();
            break;
        }
        prev_ov = ov;
        prev_t = t;
    }
    if (t_end < 0) throw state_error("impact: the contact did not end within the step limit");
    res.contact_duration = t_end - t_start;
    res.max_overlap = best_ov;
    res.max_normal_force = best_f;
    const double vrel_n = s.r2 ? double(v[1][0] - v[0][0]) : -double(v[0][0]);
    res.rebound_vn = vrel_n;
    res.restitution = vrel_n / s.vn;
    res.rebound_vt = s.r2 ? double(v[0][1] - v[1][1]) : double(v[0][1]);
    if constexpr (scene_t::rotating)
        res.rebound_omega = double(sc.particles().template column<field::angular_velocity>()[0][2]);
    else
        res.rebound_omega = s.omega;
    return res;
}

}  // namespace wetdem::analysis
