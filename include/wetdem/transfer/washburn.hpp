// Darcy/Washburn penetration, eq. (1) of the paper:
//   v_f = K/eta (2 gamma / (r s) - (h/l) rho g)   i.e.   ds/dt = a/s - b,
//   a = 2 K gamma / (eta r),  b = K rho g (h/l) / eta,  s(t0) = s0 = 5e-4 m.
// a/s0 can be very large, so an explicit step on s is inaccurate at DEM steps
// (../shared/MODELS.md). We step with the exact solution instead:
//   b = 0:  s^2 = s^2_old + 2 a dt
//   b != 0: t(s) - t(s_old) = (s_old - s)/b + (a/b^2) ln((a - b s_old)/(a - b s)),
// solved for s by Newton's method on a cancellation-free form. With b > 0 (rising liquid)
// the front stops at the Jurin depth a/b.
#pragma once

#include <cmath>
#include <limits>

namespace wetdem::transfer {

namespace detail {
/// log1p(x) - x, accurate also for small |x|.
inline double log1p_minus_x(double x) {
    if (std::abs(x) < 1e-3) {
        const double x2 = x * x;
        return x2 * (-0.5 + x * (1.0 / 3 + x * (-0.25 + x * (0.2 - x / 6))));
    }
    return std::log1p(x) - x;
}
}  // namespace detail

/// Time the front takes from s0 to s: t = s(s - s0)/(a - b s) + (a/b^2)(log1p(x) - x),
/// x = b (s - s0)/(a - b s) (algebraically equal to the closed form above; exact also for b = 0).
inline double washburn_time(double s0, double s, double a, double b) {
    const double den = a - b * s;
    if (b == 0) return (s * s - s0 * s0) / (2 * a);
    const double x = b * (s - s0) / den;
    return s * (s - s0) / den + a / (b * b) * detail::log1p_minus_x(x);
}

/// Front speed ds/dt = a/s - b.
inline double washburn_speed(double s, double a, double b) { return a / s - b; }

/// s after a time dt from s (exact to round-off). Never recedes: at or beyond the Jurin depth
/// a/b (b > 0) the front stays where it is.
inline double advance_penetration(double s, double a, double b, double dt) {
    if (!(dt > 0) || !(a > 0)) return s;
    if (b == 0) return std::sqrt(s * s + 2 * a * dt);
    if (b > 0 && b * s >= a) return s;  // at the Jurin depth
    const double limit = b > 0 ? a / b : std::numeric_limits<double>::infinity();
    // start: the gravity-free step, kept below the Jurin depth
    double x = std::sqrt(s * s + 2 * a * dt);
    if (x >= limit) x = s + 0.5 * (limit - s);
    for (int it = 0; it < 60; ++it) {
        const double g = washburn_time(s, x, a, b) - dt;
        const double step = g * (a - b * x) / x;  // g / (dt/ds), dt/ds = s/(a - b s)
        double next = x - step;
        if (next <= s) next = 0.5 * (x + s);
        if (next >= limit) next = 0.5 * (x + limit);
        if (std::abs(next - x) <= 1e-15 * next) {
            x = next;
            break;
        }
        x = next;
    }
    return x;
}

}  // namespace wetdem::transfer
