// Damping coefficients that give a requested coefficient of restitution e.
//
// Linear spring-dashpot: m x'' = -k x - gamma x', gamma = 2 zeta sqrt(m k),
//   zeta = -ln e / sqrt(pi^2 + ln^2 e), exact when the contact ends at x = 0 (closed form).
// Hertz with Tsuji-type damping: m x'' = -K x^(3/2) - alpha sqrt(m K) x^(1/4) x' (Tsuji et al.
//   1992). With x = L X, t = tau s the equation becomes X'' = -X^(3/2) - alpha X^(1/4) X',
//   X(0) = 0, X'(0) = 1, so e depends on alpha only. The force is clipped at zero (no
//   attraction from damping) and e(alpha) of that clipped motion is inverted numerically
//   (see docs/models.md: the Tsuji/LIGGGHTS closed forms are off once attraction is forbidden).
#pragma once

#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "../core/error.hpp"

namespace wetdem::contact {

/// zeta(e) of the linear spring-dashpot (closed form).
inline double linear_damping_ratio(double e) {
    check::half_open("restitution", e, 0.0, 1.0, "(0, 1]");
    if (e == 1.0) return 0.0;
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

namespace detail {
struct hertz_state {
    double x, v;
};
inline hertz_state hertz_rhs(const hertz_state& s, double alpha) {
    const double x = s.x > 0 ? s.x : 0.0;
    const double f = -x * std::sqrt(x) - alpha * std::sqrt(std::sqrt(x)) * s.v;
    return {s.v, f};
}
}  // namespace detail

/// Restitution of the clipped, damped Hertz contact for damping factor alpha, RK4 with step h in
/// the dimensionless variables; the contact ends when the (unclipped) force reaches zero while
/// separating or the overlap returns to zero. The X^(1/4) start limits RK4 to order 5/4.
inline double hertz_restitution_rk4(double alpha, double h) {
    using detail::hertz_rhs;
    detail::hertz_state s{0.0, 1.0};
    auto force = [alpha](const detail::hertz_state& q) {
        const double x = q.x > 0 ? q.x : 0.0;
        return x * std::sqrt(x) + alpha * std::sqrt(std::sqrt(x)) * q.v;
    };
    double t = 0.0;
    for (int it = 0; it < 10000000; ++it) {
        const auto k1 = hertz_rhs(s, alpha);
        const auto k2 = hertz_rhs({s.x + 0.5 * h * k1.x, s.v + 0.5 * h * k1.v}, alpha);
        const auto k3 = hertz_rhs({s.x + 0.5 * h * k2.x, s.v + 0.5 * h * k2.v}, alpha);
        const auto k4 = hertz_rhs({s.x + h * k3.x, s.v + h * k3.v}, alpha);
        const detail::hertz_state n{s.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
                                    s.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
        t += h;
        if (n.v < 0) {
            // separating: stop where the force first vanishes or the overlap closes
            const double f0 = force(s), f1 = force(n);
            if (f1 <= 0 || n.x <= 0) {
                double w = 1.0;
                if (f1 <= 0 && f0 > 0) w = f0 / (f0 - f1);
                else if (n.x <= 0 && s.x > 0) w = s.x / (s.x - n.x);
                return -(s.v + w * (n.v - s.v));
            }
        }
        s = n;
    }
    throw state_error("hertz_restitution: no separation (alpha too large)");
}

/// Forward map e(alpha): RK4 at h and h/2, Richardson-extrapolated with the order 5/4
/// (relative error about 1e-8).
inline double hertz_restitution(double alpha) {
    const double h = 4e-4;
    const double coarse = hertz_restitution_rk4(alpha, h), fine = hertz_restitution_rk4(alpha, 0.5 * h);
    return fine + (fine - coarse) / (std::pow(2.0, 1.25) - 1.0);
}

/// alpha(e) for the clipped Hertz contact: inverse of hertz_restitution, cached per e.
inline double hertz_damping_factor(double e) {
    check::half_open("restitution", e, 0.0, 1.0, "(0, 1]");
    if (e == 1.0) return 0.0;
    static std::mutex mutex;
    static std::map<double, double> cache;
    {
        std::lock_guard lock(mutex);
        if (auto it = cache.find(e); it != cache.end()) return it->second;
    }
    // e(alpha) decreases monotonically; bracket then bisect in alpha.
    double lo = 0.0, hi = 1.0;
    while (hertz_restitution(hi) > e) {
        lo = hi;
        hi *= 2.0;
        if (hi > 1e4) throw invalid_parameter("restitution", e, "(0, 1]: too small to reach");
    }
    for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (hertz_restitution(mid) > e ? lo : hi) = mid;
    }
    const double alpha = 0.5 * (lo + hi);
    std::lock_guard lock(mutex);
    cache.emplace(e, alpha);
    return alpha;
}

}  // namespace wetdem::contact
