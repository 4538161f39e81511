// Liquid bridge between two spheres or a sphere and a wall (paper section 4.1, eq. 3):
//   F = 2 pi r_harm gamma F*,   r_harm = R1 R2 / (R1 + R2)
// an attractive force along the line of centres, acting from contact up to the rupture distance.
// F* is Mikami et al. (1998)'s regression (the paper's choice) or one of Willett et al. (2000)'s.
//
// Dimensionless variables: every regression here was fitted for two equal spheres of radius R,
// with h* = h / R, V* = V / R^3 (h the surface gap, V the bridge volume). For unequal spheres we
// use R = 2 r_harm = 2 R1 R2 / (R1 + R2) everywhere (Derjaguin's effective radius, the one
// Willett et al. 2000 use for unequal spheres): it is the sphere radius for equal spheres, so
// F = 2 pi r_harm gamma F* is then Mikami's pi R gamma F*. A wall is a sphere of infinite radius:
// r_harm -> R1, R -> 2 R1 (which gives the sphere-plane limit 4 pi R1 gamma cos(theta) at contact
// of the Willett forms; Yade's ViscElCap law uses R = R1 for walls, half of that).
//
// The plain-scalar functions are noexcept and branch-light (selects, no throws) for the force
// loop; `liquid_bridge` validates its parameters once, and its quantity overloads validate the
// geometry as well.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numbers>

#include "../config.hpp"
#include "../core/error.hpp"
#include "../units/quantities.hpp"

namespace wetdem::contact::bridge {

/// r_harm = R1 R2 / (R1 + R2) (paper eq. 3). For a wall call with r1 alone: r_harm = R1.
template <class T>
constexpr T harmonic_radius(T r1, T r2) noexcept {
    return r1 * r2 / (r1 + r2);
}
template <class T>
constexpr T harmonic_radius(T r1) noexcept {
    return r1;
}

/// The radius that makes gap and volume dimensionless: R = 2 r_harm (see the header comment).
template <class T>
constexpr T scaling_radius(T r_harm) noexcept {
    return T(2) * r_harm;
}

// ---- Mikami et al. (1998), Chem. Eng. Sci. 53(10) 1927-1940 ---------------------------------

/// Mikami's regression F*(h*, V*, theta), theta in radians:
///   F* = exp(A h* + B) + C,  A = -1.1 V*^-0.53,
///   B = (-0.34 L - 0.96) theta^2 - 0.019 L + 0.48,  C = 0.0042 L + 0.078,
/// with L = log10 V*. The logarithm is quoted both as ln and as log10; we read log10 (Yade's and
/// LIGGGHTS' natural-log coefficients 0.148, 0.0082, 0.0018 are this reading, and against exact
/// Young-Laplace bridges the ln reading makes the force grow with the contact angle:
/// ../shared/MODELS.md, docs/liquid_bridge.md).
template <class T>
WETDEM_ALWAYS_INLINE T mikami_fstar(T h_star, T v_star, T theta) noexcept {
    // one logarithm for both: log10 V* = ln V* / ln 10, V*^-0.53 = exp(-0.53 ln V*)
    const T ln_v = std::log(v_star);
    const T l = ln_v * T(0.43429448190325182765);
    const T a = T(-1.1) * std::exp(T(-0.53) * ln_v);
    const T b = (T(-0.34) * l - T(0.96)) * theta * theta - T(0.019) * l + T(0.48);
    const T c = T(0.0042) * l + T(0.078);
    return std::exp(a * h_star + b) + c;
}

/// Eq. (3) with Mikami's F*: F = 2 pi r_harm gamma F*(h/R, V/R^3, theta), R = 2 r_harm. A
/// negative gap (overlapping spheres) holds the contact value h = 0. No rupture test here.
template <class T>
WETDEM_ALWAYS_INLINE T mikami_force(T r_harm, T gap, T volume, T gamma, T theta) noexcept {
    const T r = scaling_radius(r_harm);
    const T h = std::max(gap, T(0));
    return T(2 * std::numbers::pi) * r_harm * gamma * mikami_fstar(h / r, volume / (r * r * r), theta);
}

/// Mikami's fit range, as commonly quoted (the primary paper could not be checked here:
/// unverified): 1e-5 <= V* <= 0.1 and 0 <= theta <= 40 deg; and a bridge exists,
/// 0 <= h* <= S_c* (Lian's rupture distance over R). Against exact Young-Laplace bridges the
/// log10 reading is best for V* >= 1e-3, theta <= 20 deg (docs/liquid_bridge.md).
inline constexpr double mikami_v_star_min = 1e-5;
inline constexpr double mikami_v_star_max = 0.1;
inline constexpr double mikami_theta_max = 40.0 * std::numbers::pi / 180.0;

/// Which of Mikami's ranges a point lies in. Outside them the regressions still evaluate (the
/// force loop never checks); this only flags the point.
struct fit_range {
    bool volume;  ///< mikami_v_star_min <= V* <= mikami_v_star_max
    bool angle;   ///< 0 <= theta <= mikami_theta_max
    bool gap;     ///< 0 <= h* <= S_c* (Lian)
    constexpr bool all() const noexcept { return volume && angle && gap; }
};

// ---- rupture ---------------------------------------------------------------------------------

/// Lian et al. (1993): S_c = (1 + theta/2) V^(1/3), the full surface gap, theta in radians.
template <class T>
WETDEM_ALWAYS_INLINE T lian_rupture_distance(T volume, T theta) noexcept {
    return (T(1) + T(0.5) * theta) * std::cbrt(volume);
}

/// Willett et al. (2000) eq. (15): S_c* = (1 + theta/2)(V*^(1/3) + 0.1 V*^(2/3)) with
/// S_c* = S_c / R, V* = V / R^3, i.e. S_c = (1 + theta/2)(V^(1/3) + 0.1 V^(2/3) / R), R = 2 r_harm
/// (the form in Yade's ViscoelasticCapillarPM.cpp, critDist, which cites that equation).
template <class T>
WETDEM_ALWAYS_INLINE T willett_rupture_distance(T r_harm, T volume, T theta) noexcept {
    const T c = std::cbrt(volume);
    return (T(1) + T(0.5) * theta) * (c + T(0.1) * c * c / scaling_radius(r_harm));
}

/// Mikami's fit range check for one point (theta in radians).
template <class T>
inline fit_range validity(T h_star, T v_star, T theta) noexcept {
    const T sc_star = (T(1) + T(0.5) * theta) * std::cbrt(v_star);
    return {v_star >= T(mikami_v_star_min) && v_star <= T(mikami_v_star_max),
            theta >= T(0) && theta <= T(mikami_theta_max), h_star >= T(0) && h_star <= sc_star};
}

// ---- Willett et al. (2000), Langmuir 16, 9396-9405 -------------------------------------------

/// Willett's closed form: F = 2 pi R gamma cos(theta) / (1 + 1.05 s + 2.5 s^2), s = h sqrt(R/V),
/// h the full gap (their eq. 12 with the half gap S = h/2: 1 + 2.1 S+ + 10 S+^2), R = 2 r_harm.
/// Simple, but off by up to about 50 % against exact bridges (MODELS.md).
template <class T>
WETDEM_ALWAYS_INLINE T willett_force(T r_harm, T gap, T volume, T gamma, T theta) noexcept {
    const T r = scaling_radius(r_harm);
    const T s = std::max(gap, T(0)) * std::sqrt(r / volume);
    return T(2 * std::numbers::pi) * r * gamma * std::cos(theta) / (T(1) + s * (T(1.05) + T(2.5) * s));
}

/// Willett's full regression (their appendix), theta in radians:
///   ln F* = f1 - f2 exp(f3 ln S+ + f4 ln^2 S+),  S+ = (h/2) sqrt(R/V),  F = 2 pi R gamma F*,
/// f1..f4 polynomials in theta and ln V*. Coefficients as transcribed in Yade's
/// ViscoelasticCapillarPM.cpp (Willett_numeric_f); the theta = 0 ones agree with LIGGGHTS-PFM's
/// cohesion_model_capillary_model_Willett (which multiplies ln V* by 2.3, giving F*(0) > 1 at
/// small V*: we do not follow that). Checked against exact Young-Laplace bridges in
/// docs/liquid_bridge.md. At contact S+ is floored at 1e-6 (the fit's ln S+ term is then
/// negligible wherever f4 < 0, i.e. across the fitted range).
template <class T>
WETDEM_ALWAYS_INLINE T willett_full_fstar(T s_plus, T v_star, T theta) noexcept {
    const T t = theta, t2 = theta * theta;
    const T l = std::log(v_star), l2 = l * l, l3 = l2 * l;
    const T f1 = (T(-0.44507) + T(0.050832) * t - T(1.1466) * t2) +
                 (T(-0.1119) - T(0.000411) * t - T(0.1490) * t2) * l +
                 (T(-0.012101) - T(0.0036456) * t - T(0.01255) * t2) * l2 +
                 (T(-0.0005) - T(0.0003505) * t - T(0.00029076) * t2) * l3;
    const T f2 = (T(1.9222) - T(0.57473) * t - T(1.2918) * t2) +
                 (T(-0.0668) - T(0.1201) * t - T(0.22574) * t2) * l +
                 (T(-0.0013375) - T(0.0068988) * t - T(0.01137) * t2) * l2;
    const T f3 = (T(1.268) - T(0.01396) * t - T(0.23566) * t2) +
                 (T(0.198) + T(0.092) * t - T(0.06418) * t2) * l +
                 (T(0.02232) + T(0.02238) * t - T(0.009853) * t2) * l2 +
                 (T(0.0008585) + T(0.001318) * t - T(0.00053) * t2) * l3;
    const T f4 = (T(-0.010703) + T(0.073776) * t - T(0.34742) * t2) +
                 (T(0.03345) + T(0.04543) * t - T(0.09056) * t2) * l +
                 (T(0.0018574) + T(0.004456) * t - T(0.006257) * t2) * l2;
    const T ls = std::log(std::max(s_plus, T(1e-6)));
    return std::exp(f1 - f2 * std::exp(f3 * ls + f4 * ls * ls));
}

/// Force from Willett's full regression: F = 2 pi R gamma F*(S+, V*, theta), R = 2 r_harm.
template <class T>
WETDEM_ALWAYS_INLINE T willett_full_force(T r_harm, T gap, T volume, T gamma, T theta) noexcept {
    const T r = scaling_radius(r_harm);
    const T s_plus = T(0.5) * std::max(gap, T(0)) * std::sqrt(r / volume);
    return T(2 * std::numbers::pi) * r * gamma * willett_full_fstar(s_plus, volume / (r * r * r), theta);
}

// ---- regime -----------------------------------------------------------------------------------

/// States of the liquid in a packing by its saturation S (liquid volume / pore volume), Newitt &
/// Conway-Jones (1958): pendular (separate bridges), funicular (bridges merge, pores partly full),
/// capillary (pores full). The thresholds are approximate; we default to S <= 0.25 pendular and
/// S >= 0.8 capillary, the values usually quoted after Newitt & Conway-Jones (MercuryDPM's docs
/// put the pendular limit at 0.3).
enum class regime : std::uint8_t { pendular = 0, funicular = 1, capillary = 2 };

template <class T>
constexpr regime classify_saturation(T saturation, T pendular_max = T(0.25), T capillary_min = T(0.8)) noexcept {
    return saturation >= capillary_min ? regime::capillary
           : saturation > pendular_max ? regime::funicular
                                       : regime::pendular;
}

/// Choice: the paper applies the bridge model in the pendular *and* funicular states
/// (section 4.1); a funicular contact gets the pendular pair force of its bridge volume (no
/// multi-particle clusters). Capillary (saturated) contacts belong to the suspension model.
constexpr bool pair_bridge_applies(regime r) noexcept {
    return r != regime::capillary;
}

inline const char* name(regime r) {
    switch (r) {
        case regime::pendular: return "pendular";
        case regime::funicular: return "funicular";
        case regime::capillary: return "capillary";
    }
    return "?";
}

// ---- the policy ---------------------------------------------------------------------------------

enum class force_law : std::uint8_t {
    mikami = 0,       ///< Mikami et al. (1998), eq. (3) of the paper (default)
    willett = 1,      ///< Willett et al. (2000) closed form
    willett_full = 2  ///< Willett et al. (2000) full regression
};
enum class rupture_law : std::uint8_t {
    lian = 0,    ///< Lian et al. (1993), (1 + theta/2) V^(1/3) (default)
    willett = 1  ///< Willett et al. (2000) eq. (15), adds the 0.1 V*^(2/3) term
};

inline const char* name(force_law l) {
    switch (l) {
        case force_law::mikami: return "mikami";
        case force_law::willett: return "willett";
        case force_law::willett_full: return "willett_full";
    }
    return "?";
}
inline const char* name(rupture_law l) {
    return l == rupture_law::lian ? "lian" : "willett";
}

/// A liquid: surface tension and contact angle, validated once, plus the choice of force and
/// rupture law. `force` assumes a bridge exists (it formed at contact: that history is the
/// engine's) and returns the attractive magnitude, 0 at and beyond the rupture distance and for
/// an empty bridge (V <= 0).
struct liquid_bridge {
    static constexpr const char* name = "liquid_bridge";

    double surface_tension;  ///< gamma (N/m), > 0
    double contact_angle;    ///< theta (rad), [0, pi/2); average the two solids' angles, not their product
    force_law law = force_law::mikami;
    rupture_law rupture = rupture_law::lian;

    /// Quantities at the API: gamma (a surface_tension kind), theta (a plane angle).
    liquid_bridge(units::surface_tension gamma, units::plane_angle theta, force_law f = force_law::mikami,
                  rupture_law r = rupture_law::lian)
        : liquid_bridge(from_si(gamma.si(), units::si_value(theta), f, r)) {}

    /// The same from SI numbers (N/m, rad), validated.
    static liquid_bridge from_si(double gamma, double theta, force_law f = force_law::mikami,
                                 rupture_law r = rupture_law::lian) {
        check::positive("surface_tension", gamma);
        if (!(theta >= 0.0 && theta < std::numbers::pi / 2))
            throw invalid_parameter("contact_angle", theta, "[0, pi/2) rad");
        if (f != force_law::mikami && f != force_law::willett && f != force_law::willett_full)
            throw invalid_parameter("force_law", double(static_cast<int>(f)), "mikami, willett, willett_full");
        if (r != rupture_law::lian && r != rupture_law::willett)
            throw invalid_parameter("rupture_law", double(static_cast<int>(r)), "lian, willett");
        return liquid_bridge(gamma, theta, f, r, raw{});
    }

    /// Rupture distance (full surface gap, m) of a bridge of volume V between radii r1 and r2.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T rupture_distance(T r1, T r2, T volume) const noexcept {
        return rupture_of(harmonic_radius(r1, r2), std::max(volume, T(0)));
    }
    /// Against a wall (a sphere of infinite radius): r_harm = r1.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T rupture_distance_wall(T r1, T volume) const noexcept {
        return rupture_of(harmonic_radius(r1), std::max(volume, T(0)));
    }

    /// Whether a bridge of volume V holds at surface gap `gap`: gap < rupture_distance(r1, r2, V).
    /// Lian's S_c = k V^(1/3) is tested as gap^3 < k^3 V, without the cube root (the same answer
    /// but at a rounding tie).
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE bool holds(T r1, T r2, T gap, T volume) const noexcept {
        return holds_of(harmonic_radius(r1, r2), gap, std::max(volume, T(0)));
    }
    /// Against a wall: r_harm = r1.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE bool holds_wall(T r1, T gap, T volume) const noexcept {
        return holds_of(harmonic_radius(r1), gap, std::max(volume, T(0)));
    }

    /// The force (N) of a bridge the caller knows holds (holds() is true): force() without its
    /// rupture test (still 0 for V <= 0).
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T holding_force(T r1, T r2, T gap, T volume) const noexcept {
        return filled_force(harmonic_radius(r1, r2), gap, volume);
    }
    /// Against a wall: r_harm = r1.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T holding_force_wall(T r1, T gap, T volume) const noexcept {
        return filled_force(harmonic_radius(r1), gap, volume);
    }

    /// Attractive force magnitude (N) at surface gap `gap` (negative: overlap, holds the contact
    /// value); 0 for gap >= rupture distance or V <= 0.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T force(T r1, T r2, T gap, T volume) const noexcept {
        return force_of(harmonic_radius(r1, r2), gap, volume);
    }
    /// Against a wall: r_harm = r1.
    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T force_wall(T r1, T gap, T volume) const noexcept {
        return force_of(harmonic_radius(r1), gap, volume);
    }

    /// Whether (h*, V*, theta) of this pair lies in Mikami's fit range (R = 2 r_harm).
    template <std::floating_point T>
    fit_range mikami_range(T r1, T r2, T gap, T volume) const noexcept {
        const T r = scaling_radius(harmonic_radius(r1, r2));
        return validity(gap / r, volume / (r * r * r), T(contact_angle));
    }

    // Checked versions with quantities: reject bad geometry, naming the parameter and its value.
    units::force force(units::length r1, units::length r2, units::length gap, units::liquid_volume volume) const {
        const double a = check::positive("r1", units::si_value(r1)), b = check::positive("r2", units::si_value(r2));
        const double v = check::non_negative("volume", volume.si());
        return units::force::from_value(force(a, b, check::finite("gap", units::si_value(gap)), v));
    }
    units::force force_wall(units::length r1, units::length gap, units::liquid_volume volume) const {
        const double a = check::positive("r1", units::si_value(r1));
        const double v = check::non_negative("volume", volume.si());
        return units::force::from_value(force_wall(a, check::finite("gap", units::si_value(gap)), v));
    }
    units::length rupture_distance(units::length r1, units::length r2, units::liquid_volume volume) const {
        const double a = check::positive("r1", units::si_value(r1)), b = check::positive("r2", units::si_value(r2));
        return units::length::from_value(rupture_distance(a, b, check::non_negative("volume", volume.si())));
    }
    units::length rupture_distance_wall(units::length r1, units::liquid_volume volume) const {
        const double a = check::positive("r1", units::si_value(r1));
        return units::length::from_value(rupture_distance_wall(a, check::non_negative("volume", volume.si())));
    }

private:
    struct raw {};
    liquid_bridge(double g, double t, force_law f, rupture_law r, raw)
        : surface_tension(g), contact_angle(t), law(f), rupture(r) {}

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T rupture_of(T r_harm, T volume) const noexcept {
        const T theta = T(contact_angle);
        return rupture == rupture_law::lian ? lian_rupture_distance(volume, theta)
                                            : willett_rupture_distance(r_harm, volume, theta);
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE bool holds_of(T r_harm, T gap, T volume) const noexcept {
        if (rupture == rupture_law::lian) {  // gap < k V^(1/3), k = 1 + theta/2
            const T k = T(1) + T(0.5) * T(contact_angle);
            return gap < T(0) || gap * gap * gap < k * k * k * volume;
        }
        return gap < rupture_of(r_harm, volume);
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T law_force(T r_harm, T gap, T volume) const noexcept {
        const T gamma = T(surface_tension), theta = T(contact_angle);
        switch (law) {
            case force_law::willett: return willett_force(r_harm, gap, volume, gamma, theta);
            case force_law::willett_full: return willett_full_force(r_harm, gap, volume, gamma, theta);
            default: return mikami_force(r_harm, gap, volume, gamma, theta);
        }
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T filled_force(T r_harm, T gap, T volume) const noexcept {
        // an empty bridge evaluates at a harmless volume and is then masked out (no branch on V)
        const bool filled = volume > T(0);
        const T f = law_force(r_harm, gap, filled ? volume : T(1e-3) * r_harm * r_harm * r_harm);
        return filled ? f : T(0);
    }

    template <std::floating_point T>
    WETDEM_ALWAYS_INLINE T force_of(T r_harm, T gap, T volume) const noexcept {
        // the rupture distance itself, so that the force is 0 at exactly rupture_distance()
        const T f = filled_force(r_harm, gap, volume);
        return gap < rupture_of(r_harm, std::max(volume, T(0))) ? f : T(0);
    }
};

}  // namespace wetdem::contact::bridge

namespace wetdem::contact {
using bridge::liquid_bridge;
}  // namespace wetdem::contact
