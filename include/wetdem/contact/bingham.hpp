// Suspension contact (paper section 4.2, eq. 4). Two double-layer particles whose liquid layers
// have merged shear the layer between their cores; the layer is a Bingham (or Herschel-Bulkley)
// fluid, and Rumpf's relation between the stress in a packing of spheres and its contact forces,
//   sigma = phi k / (4 pi r^2) F                                    (eq. 4, the paper's ref. [5]),
// turns the layer's shear stress into a contact force:
//   gammadot = |v_t| / h          v_t: relative tangential velocity of the contact points,
//                                  h: liquid layer between the cores, film_i + film_j - overlap,
//                                     never below h_min (a floor against division by zero)
//   tau      = tau(gammadot)       Bingham tau0 + mu_p gammadot, Herschel-Bulkley tau0 + K gammadot^n
//   F_t      = -(4 pi r^2 / (phi k)) tau v_t / |v_t|    on i, opposing i's slip; j gets -F_t
// k is the coordination number and phi the local solid fraction (the scene computes both).
//
// Tangential only: eq. (4) converts a shear stress, and the paper gives no squeeze-film (normal)
// part; the normal slot (Hertz, linear) keeps carrying the normal force of the cores.
//
// Regularisation (Papanastasiou 1987, J. Rheol. 31(5) 385-404): the yield term is
//   tau0 (1 - exp(-m gammadot)),   m a time (s),
// so tau(0) = 0, tau < tau0 + mu_p gammadot everywhere, and tau0 is the least upper bound of the
// resisting stress as gammadot -> 0 (|tau - (tau0 + mu_p gammadot)| = tau0 exp(-m gammadot)).
// Chosen over a Coulomb-like stick (an elastic spring capped at the yield force) because it is
// memoryless: no per-contact history to store, carry across model switches (bridge <->
// suspension) or rotate, no elastic modulus of the paste that the paper does not give, and a
// branch-free kernel that vectorises. Its price is creep below the yield stress (a sub-yield
// stress tau flows at gammadot ~ tau / (m tau0)) and the stiffest viscous coefficient, at rest:
// d tau / d gammadot <= mu_p + m tau0, which `critical_time_step` bounds exactly. Pick m so that
// m gammadot >> 1 at the slowest shear rate that matters (`regularisation_time`); the step limit
// then shrinks like 1 / (m tau0).
//
// The plain-scalar functions are noexcept and branch-light for the force loop; the factories and
// the quantity overloads validate, naming the parameter and its value.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <concepts>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include "../config.hpp"
#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "../liquid/liquid.hpp"
#include "../units/quantities.hpp"
#include "../units/vector.hpp"

namespace wetdem::contact::suspension {

/// A shear rate (1/s) at the API.
using shear_rate = units::quantity<units::si::frequency>;

namespace detail {
/// exp(-x) for x >= 0 without a branch or a library call, so that a loop over contacts
/// vectorises (libm's exp does not without -ffast-math). x = n ln2 + r with |r| <= ln2/2, then
/// exp(-x) = 2^-n exp(-r), exp(-r) by its Taylor series to r^13 (truncation < 5e-18 relative);
/// x above 700 is taken as 700 (exp(-700) ~ 1e-304: the result is 0 to double precision for
/// every use here, 1 - exp(-x) = 1). Relative error a few ulp.
WETDEM_ALWAYS_INLINE double exp_neg(double x) noexcept {
    constexpr double log2e = 1.4426950408889634, ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;  // hi: 32 bits, n * hi exact
    constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
    const double xc = std::min(x, 700.0);
    const double big = xc * log2e + shifter;
    const double n = big - shifter;                  // round(x / ln2)
    const double r = (xc - n * ln2_hi) - n * ln2_lo;  // |r| <= ln2 / 2, exp(-x) = 2^-n exp(-r)
    double p = 1.0 / 6227020800.0;                   // 1/13!
    constexpr double inv_fact[13] = {1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0,
                                     1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,     1.0 / 120.0,
                                     1.0 / 24.0,        1.0 / 6.0,        0.5,             1.0,
                                     1.0};
    for (double c : inv_fact) p = c - r * p;  // sum of (-r)^k / k!, Horner
    const std::int64_t bits = (1023 - (std::bit_cast<std::int64_t>(big) & 0xffff)) << 52;  // 2^-n, n in [0, 1010]
    return p * std::bit_cast<double>(bits);
}
/// (1 - exp(-x)) / x for x >= 0, accurate through x = 0 (-> 1), branch-free: its series below
/// x = 0.1 (to x^9, truncation < 3e-18 relative), (1 - exp_neg(x)) / x above (cancellation costs
/// at most a factor 1/(1 - e^-0.1) ~ 10 on exp_neg's few ulp). Float computes in double.
template <class T>
WETDEM_ALWAYS_INLINE T one_minus_exp_over_x(T x_in) noexcept {
    const double x = double(x_in);
    double series = 1.0 / 3628800.0;  // 1/10!
    constexpr double inv_fact[9] = {1.0 / 362880.0, 1.0 / 40320.0, 1.0 / 5040.0, 1.0 / 720.0, 1.0 / 120.0,
                                    1.0 / 24.0,     1.0 / 6.0,     0.5,          1.0};
    for (double c : inv_fact) series = c - x * series;  // sum of (-x)^k / (k+1)!
    const bool small = x <= 0.1;
    const double direct = (1.0 - exp_neg(x)) / (small ? 1.0 : x);
    return T(small ? series : direct);
}
inline double regularisation(double m) {
    if (!(m > 0.0) || !std::isfinite(m)) throw invalid_parameter("m (regularisation time)", m, "(0, inf) s");
    return m;
}
}  // namespace detail

// ---- rheology ------------------------------------------------------------------------------------

/// What a rheology provides (all for plain SI numbers):
///   stress(gammadot)            tau (Pa), odd in gammadot (the stress opposes the motion)
///   secant_viscosity(gammadot)  tau / gammadot (Pa s) for gammadot >= 0, finite at 0
///   max_tangent_viscosity(g)    sup of d tau / d gammadot on [0, g] (Pa s): the step limit's input;
///                               it also bounds the secant viscosity there
template <class R>
concept rheology = requires(const R& r, double g, float gf) {
    { r.stress(g) } -> std::same_as<double>;
    { r.stress(gf) } -> std::same_as<float>;
    { r.secant_viscosity(g) } -> std::same_as<double>;
    { r.secant_viscosity(gf) } -> std::same_as<float>;
    { r.max_tangent_viscosity(g) } -> std::convertible_to<double>;
};

/// Papanastasiou's m such that the yield term reaches `fraction` of tau0 at the shear rate
/// gammadot_min: 1 - exp(-m gammadot_min) = fraction, m = -ln(1 - fraction) / gammadot_min.
inline units::time regularisation_time(shear_rate gammadot_min, double fraction = 0.99) {
    const double g = check::positive("gammadot_min", gammadot_min.value());
    check::open_interval("fraction", fraction, 0.0, 1.0, "(0, 1)");
    return units::time::from_value(-std::log1p(-fraction) / g);
}

/// Bingham fluid, regularised: tau = sign(g) [tau0 (1 - exp(-m |g|)) + mu_p |g|].
struct bingham {
    static constexpr const char* name = "bingham";
    double tau0;  ///< yield stress (Pa), >= 0
    double mu_p;  ///< plastic viscosity (Pa s), >= 0
    double m;     ///< Papanastasiou regularisation time (s), > 0

    /// Quantities at the API (kinds: a yield stress, a viscosity), validated.
    static bingham make(units::yield_stress tau0, units::viscosity mu_p, units::time m) {
        return from_si(tau0.si(), mu_p.si(), units::si_value(m));
    }
    /// From a liquid type of liquid.hpp (its yield_stress and plastic_viscosity).
    static bingham make(const liquid::liquid_type& t, units::time m) {
        return make(t.yield_stress, t.plastic_viscosity, m);
    }
    /// The same from SI numbers (Pa, Pa s, s), validated.
    static bingham from_si(double tau0, double mu_p, double m) {
        check::non_negative("tau0", tau0);
        check::non_negative("mu_p", mu_p);
        return bingham(tau0, mu_p, detail::regularisation(m));
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T stress(T gammadot) const noexcept {
        const T g = std::abs(gammadot);
        return std::copysign(T(tau0) * -std::expm1(-T(m) * g) + T(mu_p) * g, gammadot);
    }
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T secant_viscosity(T gammadot) const noexcept {
        const T g = std::abs(gammadot);
        return T(tau0) * T(m) * detail::one_minus_exp_over_x(T(m) * g) + T(mu_p);
    }
    /// mu_p + m tau0, the slope at rest (the yield term is concave, so this is its supremum).
    double max_tangent_viscosity(double = 0.0) const noexcept { return mu_p + m * tau0; }
    /// The unregularised Bingham stress tau0 + mu_p gammadot (gammadot > 0), the limit m -> inf.
    double bingham_stress(double gammadot) const noexcept { return tau0 + mu_p * gammadot; }
    /// Without validation, for a kernel whose numbers were validated where they came from (the
    /// scene's table of laws, built by from_si).
    static WETDEM_ALWAYS_INLINE bingham unchecked(double tau0, double mu_p, double m) noexcept {
        return bingham(tau0, mu_p, m);
    }

private:
    bingham(double t, double mu, double mm) noexcept : tau0(t), mu_p(mu), m(mm) {}
};

/// Herschel-Bulkley fluid, regularised: tau = sign(g) [tau0 (1 - exp(-m |g|)) + K p(|g|)], with
/// p(g) = g^n, except for shear thinning (n < 1), whose infinite slope at rest is capped by a
/// Newtonian plateau below g_c = 1/m: p(g) = g_c^(n-1) g for g < g_c (continuous at g_c). For
/// n = 1 it is the Bingham law with mu_p = K. Shear thickening (n > 1) has no cap; its step limit
/// needs the largest shear rate.
struct herschel_bulkley {
    static constexpr const char* name = "herschel_bulkley";
    double tau0;  ///< yield stress (Pa), >= 0
    double K;     ///< consistency (Pa s^n), >= 0
    double n;     ///< flow index, > 0
    double m;     ///< Papanastasiou regularisation time (s), > 0; 1/m is also the plateau rate

    /// K is given in SI (Pa s^n): a power n of a second has no unit type.
    static herschel_bulkley make(units::yield_stress tau0, double K_si, double n, units::time m) {
        return from_si(tau0.si(), K_si, n, units::si_value(m));
    }
    static herschel_bulkley from_si(double tau0, double K, double n, double m) {
        check::non_negative("tau0", tau0);
        check::non_negative("K", K);
        check::positive("n", n);
        return herschel_bulkley(tau0, K, n, detail::regularisation(m));
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T stress(T gammadot) const noexcept {
        const T g = std::abs(gammadot);
        return std::copysign(T(tau0) * -std::expm1(-T(m) * g) + power_secant(g) * g, gammadot);
    }
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T secant_viscosity(T gammadot) const noexcept {
        const T g = std::abs(gammadot);
        return T(tau0) * T(m) * detail::one_minus_exp_over_x(T(m) * g) + power_secant(g);
    }
    /// m tau0 + sup of K p'(g) on [0, gammadot_max]: K m^(1-n) (n < 1), K (n = 1),
    /// n K gammadot_max^(n-1) (n > 1).
    double max_tangent_viscosity(double gammadot_max = 0.0) const noexcept {
        const double p = n < 1.0    ? K * std::pow(m, 1.0 - n)
                         : n == 1.0 ? K
                                    : n * K * std::pow(std::max(gammadot_max, 0.0), n - 1.0);
        return m * tau0 + p;
    }

private:
    herschel_bulkley(double t, double k, double nn, double mm) : tau0(t), K(k), n(nn), m(mm) {}
    /// K p(g) / g
    template <class T>
    WETDEM_ALWAYS_INLINE T power_secant(T g) const noexcept {
        const T ge = n < 1.0 ? std::max(g, T(1) / T(m)) : g;
        return T(K) * std::pow(ge, T(n - 1.0));
    }
};

static_assert(rheology<bingham> && rheology<herschel_bulkley>);

// ---- composition -> rheology -------------------------------------------------------------------

/// Bingham parameters in SI (Pa, Pa s): what a composition law returns.
struct bingham_parameters {
    double tau0;
    double mu_p;
};

/// A composition law maps a scalar measure of the liquid's composition (for cement paste the
/// water/cement mass ratio w/c) to Bingham parameters. Any callable: a lambda, a function object;
/// no virtual call. Evaluate it when compositions change (after a transfer pass), per particle or
/// per liquid type, not per contact and step.
template <class L>
concept composition_law = std::regular_invocable<const L&, double> &&
                          std::convertible_to<std::invoke_result_t<const L&, double>, bingham_parameters>;

/// w/c = rho_w V_w / (rho_c V_c) from the volume fractions of water and cement in the liquid
/// (liquid.hpp's water_cement_rule). Pure water (no cement) gives +inf.
inline double water_cement_ratio(double water_fraction, double cement_fraction, double rho_water = 998.0,
                                 double rho_cement = 3150.0) noexcept {
    return rho_water * water_fraction / (rho_cement * cement_fraction);
}

/// Example law for cement paste, exponential in w/c:
///   tau0 = tau_ref exp(-b_tau (w/c - x_ref)),  mu_p = mu_ref exp(-b_mu (w/c - x_ref)).
/// ILLUSTRATIVE: exponential decay with w/c is the usual shape of such data, but no published fit
/// with its coefficients could be found for this library (searched; none retrievable). The
/// anchor is liquid.hpp's cement paste (w/c ~ 0.45: 20 Pa, 0.1 Pa s, "typical", after Roussel
/// 2012); the rates give 90 Pa and 0.33 Pa s at w/c = 0.30, 1.0 Pa and 0.009 Pa s at 0.75.
/// Calibrate the five numbers against rheometer data of the real cement before use.
struct exponential_water_cement {
    double x_ref = 0.45;   ///< w/c of the anchor
    double tau_ref = 20.0; ///< tau0 at x_ref (Pa)
    double b_tau = 10.0;   ///< decay rate of tau0 per unit w/c
    double mu_ref = 0.1;   ///< mu_p at x_ref (Pa s)
    double b_mu = 8.0;     ///< decay rate of mu_p per unit w/c
    double x_min = 0.30;   ///< range the numbers are meant for (not enforced; see in_range)
    double x_max = 0.75;

    bingham_parameters operator()(double w_over_c) const noexcept {
        return {tau_ref * std::exp(-b_tau * (w_over_c - x_ref)), mu_ref * std::exp(-b_mu * (w_over_c - x_ref))};
    }
    bool in_range(double w_over_c) const noexcept { return w_over_c >= x_min && w_over_c <= x_max; }
};
static_assert(composition_law<exponential_water_cement>);

/// The regularised Bingham law of a composition; the law's output is validated (an error names
/// the composition, the parameter and its value).
template <composition_law L>
bingham bingham_at(const L& law, double composition, units::time m) {
    check::finite("composition", composition);
    const bingham_parameters p = law(composition);
    const std::string at = " (composition law at " + std::to_string(composition) + ")";
    if (!(p.tau0 >= 0.0) || !std::isfinite(p.tau0)) throw invalid_parameter("tau0" + at, p.tau0, "[0, inf) Pa");
    if (!(p.mu_p >= 0.0) || !std::isfinite(p.mu_p)) throw invalid_parameter("mu_p" + at, p.mu_p, "[0, inf) Pa s");
    return bingham::from_si(p.tau0, p.mu_p, units::si_value(m));
}

// ---- geometry and eq. (4) ----------------------------------------------------------------------

/// The r of eq. (4) for spheres of (outer) radii r1, r2: 2 r1 r2 / (r1 + r2), r for equal spheres
/// (the scaling radius liquid_bridge.hpp uses too). Eq. (4) is exact only when r is half the
/// centre distance and phi the volume fraction of spheres of that radius (docs/suspension.md).
template <std::floating_point T>
constexpr T rumpf_radius(T r1, T r2) noexcept {
    return T(2) * r1 * r2 / (r1 + r2);
}
/// Against a wall: r = r1 (the limit r2 -> inf would give 2 r1, but a wall is no member of the
/// packing eq. (4) describes; what k and phi mean there is the scene's choice).
template <std::floating_point T>
constexpr T rumpf_radius(T r1) noexcept {
    return r1;
}

/// Eq. (4) solved for the force per unit stress: A = 4 pi r^2 / (phi k) (m^2), F = A tau.
template <std::floating_point T>
WETDEM_ALWAYS_INLINE T rumpf_area(T r, T phi, T k) noexcept {
    return T(4 * std::numbers::pi) * r * r / (phi * k);
}
template <std::floating_point T>
WETDEM_ALWAYS_INLINE T force_from_stress(T tau, T r, T phi, T k) noexcept {
    return rumpf_area(r, phi, k) * tau;
}
/// Eq. (4) as written: sigma = phi k F / (4 pi r^2).
template <std::floating_point T>
WETDEM_ALWAYS_INLINE T stress_from_force(T force, T r, T phi, T k) noexcept {
    return phi * k * force / (T(4 * std::numbers::pi) * r * r);
}

/// Liquid layer between the cores: h = max(film_i + film_j - overlap, h_min), with film = outer
/// radius - core radius and overlap = r_i + r_j - |x_i - x_j| of the outer spheres (the scene's
/// overlap); film_sum - overlap is the surface gap between the cores. h_min > 0 keeps the shear
/// rate finite when the cores touch or the layer is squeezed out.
template <std::floating_point T>
WETDEM_ALWAYS_INLINE T layer_thickness(T film_sum, T overlap, T h_min) noexcept {
    return std::max(film_sum - overlap, h_min);
}

/// v_t = v_rel - (v_rel . n) n, the slip of the contact points (n the unit normal).
template <std::floating_point T>
WETDEM_ALWAYS_INLINE vec3<T> tangential_velocity(const vec3<T>& normal, const vec3<T>& v_rel) noexcept {
    return v_rel - dot(v_rel, normal) * normal;
}

/// The local shear rate gammadot = |v_t| / h.
template <std::floating_point T>
WETDEM_ALWAYS_INLINE T shear_rate_of(const vec3<T>& normal, const vec3<T>& v_rel, T h) noexcept {
    return std::sqrt(norm2(tangential_velocity(normal, v_rel))) / h;
}

/// One suspension contact's response.
template <class T>
struct shear_response {
    vec3<T> force;  ///< tangential force on i (j receives -force); torques as for any tangential force
    T shear_rate;   ///< gammadot = |v_t| / h (1/s)
    T stress;       ///< tau(gammadot) (Pa)
    T damping;      ///< c = |force| / |v_t| (N s/m): force = -c v_t
};

/// Eq. (4) on the whole relative velocity (film_contact::layer): the layer is sheared and
/// squeezed, gammadot = |v_rel| / h, force = -c v_rel with c = A eta_s(gammadot) / h,
/// A = 4 pi r^2 / (phi k) and eta_s = tau / gammadot the secant viscosity, so that |force| =
/// A tau(|v_rel| / h) (and 0 without relative motion, no 0/0), opposing the relative motion of
/// the contact points. `v_rel` the velocity of i's contact point relative to j's
/// (contact::pair_kinematics), h > 0 from layer_thickness, phi in (0, 1], k > 0 (unchecked).
template <rheology R, std::floating_point T>
WETDEM_ALWAYS_INLINE shear_response<T> layer_force(const R& law, const vec3<T>& v_rel, T r, T h, T phi, T k) noexcept {
    const T g = std::sqrt(norm2(v_rel)) / h;
    const T eta = law.secant_viscosity(g);
    const T c = rumpf_area(r, phi, k) * eta / h;
    return {T(-1) * c * v_rel, g, eta * g, c};
}

/// Eq. (4) for one contact on its tangential slip (film_contact::elastic): layer_force on
/// v_t = v_rel - (v_rel . n) n, so force = -c v_t and gammadot = |v_t| / h. `normal` unit.
template <rheology R, std::floating_point T>
WETDEM_ALWAYS_INLINE shear_response<T> shear_force(const R& law, const vec3<T>& normal, const vec3<T>& v_rel, T r,
                                                   T h, T phi, T k) noexcept {
    return layer_force(law, tangential_velocity(normal, v_rel), r, h, phi, k);
}

// ---- stability -----------------------------------------------------------------------------------

/// Tangential effective mass with rotation: a tangential impulse J on a sphere of mass m and
/// moment of inertia I = f m l^2 (l the lever arm to the contact) moves its contact point by
/// J (1 + 1/f) / m, so m_t = m* / (1 + 1/f); m_t = 2/7 m* for solid spheres (f = 0.4).
template <std::floating_point T>
constexpr T tangential_effective_mass(T m_eff, T inertia_factor = T(0.4)) noexcept {
    return m_eff / (T(1) + T(1) / inertia_factor);
}

/// Worst case of the suspension contacts in a scene, for the step limit.
struct step_bounds {
    double effective_mass;      ///< smallest mass of the relative tangential motion (kg): m1 m2/(m1+m2),
                                ///< or tangential_effective_mass(m1 m2/(m1+m2)) when particles rotate
    double radius;              ///< largest r of eq. (4) (m)
    double phi_min;             ///< smallest solid fraction passed to the force, (0, 1]
    double k_min;               ///< smallest coordination number passed to the force, > 0
    double contacts = 1.0;      ///< most suspension contacts on one particle (1: an isolated pair)
    double gammadot_max = 0.0;  ///< largest shear rate (1/s); needed only for Herschel-Bulkley n > 1
};

/// Explicit-step limit. The force is F = c v_t with c <= c_max = 4 pi r^2 eta_t / (phi k h_min),
/// eta_t = max_tangent_viscosity (>= every secant viscosity). A pair's relative slip under the
/// explicit (symplectic Euler / velocity Verlet) update is v <- (1 - dt c / m*) v: it decays iff
/// dt < 2 m* / c, without a single step that raises |v| (no energy created). A particle with n_c
/// such contacts: Gershgorin's bound on the damping matrix gives dt < 2 m* / (n_c c_max) (equal
/// masses, m* = m/2). Returns 2 m* / (n_c c_max); +inf without a viscous stiffness.
template <rheology R>
double critical_time_step(const R& law, double h_min, const step_bounds& b) {
    check::positive("h_min", h_min);
    check::positive("effective_mass", b.effective_mass);
    check::positive("radius", b.radius);
    check::half_open("phi", b.phi_min, 0.0, 1.0, "(0, 1]");
    check::positive("k", b.k_min);
    if (!(b.contacts >= 1.0) || !std::isfinite(b.contacts)) throw invalid_parameter("contacts", b.contacts, "[1, inf)");
    check::non_negative("gammadot_max", b.gammadot_max);
    if constexpr (std::is_same_v<R, herschel_bulkley>)
        if (law.n > 1.0 && !(b.gammadot_max > 0.0))
            throw invalid_parameter("gammadot_max", b.gammadot_max,
                                    "(0, inf) 1/s: a shear-thickening law (n > 1) has no bounded slope");
    const double c_max = rumpf_area(b.radius, b.phi_min, b.k_min) * law.max_tangent_viscosity(b.gammadot_max) / h_min;
    if (!(c_max > 0.0)) return std::numeric_limits<double>::infinity();
    return 2.0 * b.effective_mass / (b.contacts * c_max);
}

// ---- macroscopic flow curve of a network --------------------------------------------------------

/// Rumpf factors of a network of touching equal spheres (branch d = 2r) under affine simple
/// shear with the particles not rotating (docs/suspension.md, tests/test_bingham.cpp):
/// apparent tau0 = yield tau0, apparent mu_p = viscous (d / h) mu_p. Simple cubic: exact;
/// isotropic: 3 <|n_y| sqrt(1 - n_x^2)> = 4/pi and 3 <n_y^2 (1 - n_x^2)> = 4/5 over the sphere.
struct network_factors {
    double yield;
    double viscous;
};
inline constexpr network_factors simple_cubic_network{1.0, 1.0};
inline constexpr network_factors isotropic_network{4.0 / std::numbers::pi, 0.8};

/// The macroscopic (unregularised) flow curve of contacts with parameters `contact`, branch d, layer h.
inline bingham_parameters apparent_flow_curve(const bingham_parameters& contact, network_factors f, double d,
                                              double h) noexcept {
    return {f.yield * contact.tau0, f.viscous * d / h * contact.mu_p};
}
/// Its inverse (calibration): the contact parameters that give the wanted macroscopic flow curve.
inline bingham_parameters contact_parameters_for(const bingham_parameters& macroscopic, network_factors f, double d,
                                                 double h) noexcept {
    return {macroscopic.tau0 / f.yield, macroscopic.mu_p * h / (f.viscous * d)};
}

// ---- the policy ------------------------------------------------------------------------------------

/// A suspension contact law: a rheology and the layer floor h_min, validated once. No per-contact
/// state. Per contact the scene provides the normal, the relative contact-point velocity, r
/// (rumpf_radius), the films' sum and the overlap, phi and k.
template <rheology R = bingham>
struct suspension_contact {
    static constexpr const char* name = "suspension";
    R rheology;
    double h_min;  ///< smallest layer thickness (m), > 0

    suspension_contact(const R& r, units::length h_min) : suspension_contact(from_si(r, units::si_value(h_min))) {}
    static suspension_contact from_si(const R& r, double h_min) {
        return suspension_contact(r, check::positive("h_min", h_min), raw{});
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T layer(T film_sum, T overlap) const noexcept {
        return layer_thickness(film_sum, overlap, T(h_min));
    }

    /// The tangential force on i (unchecked, noexcept).
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE shear_response<T> force(const vec3<T>& normal, const vec3<T>& v_rel, T r, T film_sum,
                                                 T overlap, T phi, T k) const noexcept {
        return shear_force(rheology, normal, v_rel, r, layer(film_sum, overlap), phi, k);
    }

    /// Checked version with quantities: rejects bad geometry, phi and k, naming them.
    units::force_vector force(const units::direction& normal, const units::velocity_vector& v_rel, units::length r,
                              units::length film_sum, units::length overlap, double phi, double k) const {
        const Eigen::Vector3d& n = normal.si();
        check::finite("normal", n.squaredNorm());
        if (std::abs(n.norm() - 1.0) > 1e-9) throw invalid_parameter("|normal|", n.norm(), "1 (within 1e-9)");
        const double rr = check::positive("r", units::si_value(r));
        const double fs = check::non_negative("film_sum", units::si_value(film_sum));
        const double ov = check::finite("overlap", units::si_value(overlap));
        check::half_open("phi", phi, 0.0, 1.0, "(0, 1]");
        check::positive("k", k);
        for (int i = 0; i < 3; ++i) check::finite("v_rel", v_rel.si()[i]);
        const auto res = force(vec3<double>(n), vec3<double>(v_rel.si()), rr, fs, ov, phi, k);
        return units::force_vector::from_si(res.force.eigen());
    }

    double critical_time_step(const step_bounds& b) const { return suspension::critical_time_step(rheology, h_min, b); }

private:
    struct raw {};
    suspension_contact(const R& r, double h, raw) : rheology(r), h_min(h) {}
};

}  // namespace wetdem::contact::suspension

namespace wetdem::contact {
using suspension::suspension_contact;
}  // namespace wetdem::contact
