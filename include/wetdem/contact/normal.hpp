// Normal contact slots. A normal slot provides
//   coefficients<T>                      per pair of materials, SI numbers
//   compile(pair_elastic, interaction)   validating step, once per material pair
//   force(overlap, vn, r_eff, m_eff, c)  -> normal_response (noexcept, no allocation)
//   elastic_energy(overlap, r_eff, c)    stored elastic energy (energy balance checks)
//   tangential_stiffness_ratio(pe, p)    k_t / k_n of the tangential spring (a constant)
//   critical_time_step(...)              stability limit of the explicit step
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "../core/error.hpp"
#include "../units/material.hpp"
#include "geometry.hpp"
#include "restitution.hpp"

namespace wetdem::contact::normal {

/// Rayleigh-wave time step of a sphere: pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
/// (Li et al. 2005; the usual DEM reference step).
inline double rayleigh_time_step(double radius, const material_si& m) {
    return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus) /
           (0.1631 * m.poisson_ratio + 0.8766);
}

/// Hertz: F = (4/3) E* sqrt(R*) delta^(3/2) - alpha(e) sqrt(m* k_n) v_n, k_n = (4/3) E* sqrt(R* delta),
/// clipped at zero (no attraction). alpha(e) from restitution.hpp gives the requested e exactly.
struct hertz {
    static constexpr const char* name = "hertz";
    template <class T>
    struct coefficients {
        T k;      ///< (4/3) E*
        T alpha;  ///< damping factor alpha(e)
    };

    template <class T>
    static coefficients<T> compile(const pair_elastic& pe, const interaction& p) {
        validate(p);
        return {T(4.0 / 3.0 * pe.e_star), T(hertz_damping_factor(p.restitution))};
    }

    template <class T>
    WETDEM_ALWAYS_INLINE static normal_response<T> force(T overlap, T vn, T r_eff, T m_eff,
                                                         const coefficients<T>& c) noexcept {
        const T kn = c.k * std::sqrt(r_eff * overlap);
        const T gamma = c.alpha * std::sqrt(m_eff * kn);
        const T f = kn * overlap - gamma * vn;
        return {std::max(f, T(0)), kn, gamma};
    }

    template <class T>
    static double elastic_energy(double overlap, double r_eff, const coefficients<T>& c) {
        // integral of k sqrt(R) d^(3/2): (2/5) k sqrt(R) d^(5/2)
        return 0.4 * c.k * std::sqrt(r_eff) * std::pow(overlap, 2.5);
    }

    /// Mindlin no-slip tangential stiffness k_t = 8 G* a over k_n = (4/3) E* a (a constant).
    static double tangential_stiffness_ratio(const pair_elastic& pe, const interaction&) {
        return 8.0 * pe.g_star / (4.0 / 3.0 * pe.e_star);
    }

    /// Explicit-step stability: the Rayleigh time of the smallest sphere of either material.
    template <class T>
    static double critical_time_step(const coefficients<T>&, const material_si& a,
                                     const material_si& b, double r_min_a, double r_min_b,
                                     double, double) {
        double dt = std::numeric_limits<double>::infinity();
        if (r_min_a > 0) dt = std::min(dt, rayleigh_time_step(r_min_a, a));
        if (r_min_b > 0) dt = std::min(dt, rayleigh_time_step(r_min_b, b));
        return dt;
    }
};

/// Linear spring-dashpot: F = k_n delta - gamma v_n, gamma = 2 zeta(e) sqrt(m* k_n) (closed form);
/// the force may turn slightly attractive just before separation, exactly as in the analytic
/// solution that gives e.
struct linear {
    static constexpr const char* name = "linear";
    template <class T>
    struct coefficients {
        T k;     ///< k_n (N/m)
        T zeta2; ///< 2 zeta(e)
    };

    template <class T>
    static coefficients<T> compile(const pair_elastic&, const interaction& p) {
        validate(p);
        if (!p.normal_stiffness)
            throw invalid_parameter("normal_stiffness", 0.0,
                                    "(0, inf) N/m: the linear law needs interaction.normal_stiffness");
        return {T(p.normal_stiffness->si()), T(2.0 * linear_damping_ratio(p.restitution))};
    }

    template <class T>
    WETDEM_ALWAYS_INLINE static normal_response<T> force(T overlap, T vn, T, T m_eff,
                                                         const coefficients<T>& c) noexcept {
        const T gamma = c.zeta2 * std::sqrt(m_eff * c.k);
        return {c.k * overlap - gamma * vn, c.k, gamma};
    }

    template <class T>
    static double elastic_energy(double overlap, double, const coefficients<T>& c) {
        return 0.5 * c.k * overlap * overlap;
    }

    /// Cundall-Strack tangential spring: k_t / k_n = interaction.tangential_stiffness_ratio.
    static double tangential_stiffness_ratio(const pair_elastic&, const interaction& p) {
        return p.tangential_stiffness_ratio;
    }

    /// Exact limit of one damped spring under leapfrog / velocity Verlet:
    /// dt < 2 (sqrt(1 + zeta^2) - zeta) / omega_0, omega_0 = sqrt(k / m*).
    template <class T>
    static double critical_time_step(const coefficients<T>& c, const material_si&,
                                     const material_si&, double, double, double m_min_a,
                                     double m_min_b) {
        double m = 0;
        if (m_min_a > 0 && m_min_b > 0) m = m_min_a * m_min_b / (m_min_a + m_min_b);
        else m = std::max(m_min_a, m_min_b);
        if (m <= 0) return std::numeric_limits<double>::infinity();
        const double zeta = 0.5 * double(c.zeta2);
        return 2.0 * (std::sqrt(1 + zeta * zeta) - zeta) / std::sqrt(double(c.k) / m);
    }
};

}  // namespace wetdem::contact::normal
