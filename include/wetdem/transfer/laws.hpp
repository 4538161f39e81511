// Liquid transfer on contact (paper section 3). A transfer policy is `transfer::none` (a dry
// scene: no moisture columns, no moisture work) or `transfer::moisture<K, Laws...>`: K liquid
// constituents and the laws that move liquid between two touching particles, summed:
//   washburn_darcy          eq. (1): capillary imbibition into the receiver's pores
//   first_contact_adhesion  a fixed volume sticks to a dry particle at its first liquid contact
//   shear_exchange          eq. (2): exchange volume V_min (gammadot / gammadot_ref) dt x
//   equalisation            compositions of touching wet particles equalise (Figure 4, right)
// Each law is a small struct with a static `apply(contact&)` that adds to the contact's net flow
// (giver -> receiver) and/or its two-way exchange volume.
//
// Roles: of two touching particles the one with the larger saturation (liquid / capacity; a
// liquid particle counts as infinitely saturated) gives, the other receives; at equal saturation
// (two liquid particles, two saturated ones) there is no net flow, only exchange, which mixes
// their compositions (Figure 4, "exchange with equalisation").
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "../core/type_list.hpp"
#include "../liquid/moisture.hpp"
#include "../units/quantities.hpp"
#include "washburn.hpp"

namespace wetdem {
struct transfer_tag {};
}  // namespace wetdem

namespace wetdem::transfer {

/// Scene-wide transfer parameters (quantities at the API).
struct parameters {
    units::length initial_penetration_depth{5e-4 * units::metres};  ///< s0 of eq. (1)
    units::liquid_volume adhesion_volume{0.0 * units::cubic_metres};  ///< first-contact adhesion
    units::quantity<units::si::frequency> exchange_fraction{0.0 * units::si::hertz};  ///< x of eq. (2), per second
    units::quantity<units::si::frequency> reference_shear_rate{1.0 * units::si::hertz};  ///< gammadot_ref
    /// Rate of the composition exchange at rest: V_min * rate * dt is swapped both ways per step.
    units::quantity<units::si::frequency> equalisation_rate{0.0 * units::si::hertz};
    units::length fine_grain_radius{1e-4 * units::metres};  ///< finer real grains may turn suspension
    double suspension_saturation = 1.0;  ///< liquid / capacity at which a fine particle is suspension
    /// A liquid particle that has shrunk below this fraction of its volume at insertion passes the
    /// rest to the particle it gives to most and is removed.
    double dissolve_fraction = 0.1;
    units::liquid_volume quantum{1e-21 * units::cubic_metres};  ///< unit of the integer liquid store
    /// Fastest growth of a receiver's outer radius as its film thickens: the liquid (volume, mass)
    /// moves at once, the sphere follows at this speed. A radius that jumped would overlap every
    /// neighbour in a packed bed by the jump at once and launch them with the stored elastic
    /// energy; growing at this speed it pushes them as a contact closing this slowly would.
    units::velocity film_growth_speed{0.05 * units::metres_per_second};
};

/// Parameters in SI, validated.
struct parameters_si {
    double s0, adhesion_volume, exchange_fraction, reference_shear_rate, equalisation_rate, fine_grain,
        suspension_saturation, dissolve_fraction, quantum, film_growth_speed;
};

inline parameters_si validate(const parameters& p) {
    parameters_si s{};
    s.s0 = check::positive("initial_penetration_depth", units::si_value(p.initial_penetration_depth));
    s.adhesion_volume = check::non_negative("adhesion_volume", p.adhesion_volume.si());
    s.exchange_fraction = check::non_negative("exchange_fraction", p.exchange_fraction.value());
    s.reference_shear_rate = check::positive("reference_shear_rate", p.reference_shear_rate.value());
    s.equalisation_rate = check::non_negative("equalisation_rate", p.equalisation_rate.value());
    s.fine_grain = check::non_negative("fine_grain_radius", units::si_value(p.fine_grain_radius));
    s.suspension_saturation = check::positive("suspension_saturation", p.suspension_saturation);
    s.dissolve_fraction = check::open_interval("dissolve_fraction", p.dissolve_fraction, 0.0, 1.0, "(0, 1)");
    s.quantum = check::positive("quantum", p.quantum.si());
    s.film_growth_speed = check::positive("film_growth_speed", p.film_growth_speed.value());
    return s;
}

/// What a law sees of one giver -> receiver contact (SI doubles), and what it produces.
struct contact {
    // geometry and motion
    double area;        ///< contact area pi a^2 of the two spheres' intersection circle
    double distance;    ///< l: distance of the centres
    double rise;        ///< h: height of the receiver's centre above the giver's
    double shear_rate;  ///< |relative tangential velocity| / l
    double dt;
    double gravity;     ///< |g|
    // the giver's liquid
    double giver_liquid, surface_tension, viscosity, density;
    /// the giver is fluid: a liquid particle (no core) or a suspension particle, which "can also
    /// be considered as liquid" (section 3); moist two-layer particles pass liquid on only by
    /// the shear exchange of eq. (2)
    bool giver_is_fluid;
    // the receiver
    double receiver_liquid, receiver_capacity, grain_radius, permeability;
    double penetration;  ///< s of the receiver before this step
    bool receiver_solid, receiver_wetted, saturation_differs;
    double v_min;        ///< the smaller of the two particles' volumes
    const parameters_si* p;
    // results
    double flow = 0;             ///< net volume giver -> receiver this step
    double exchange = 0;         ///< volume swapped both ways (mixing)
    double new_penetration = 0;  ///< s of the receiver after this step
};

/// Eq. (1): the capillary front advances by the exact Washburn step; the volume it draws is the
/// contact area times that advance. From a fluid giver (liquid or suspension particle) into a
/// solid receiver with room below its capacity; a full receiver draws nothing, its front stays.
struct washburn_darcy {
    static constexpr const char* name = "washburn_darcy";
    static void apply(contact& c) {
        if (!c.giver_is_fluid || !c.receiver_solid || !(c.receiver_liquid < c.receiver_capacity)) return;
        if (!(c.permeability > 0) || !(c.grain_radius > 0)) return;
        const double a = 2 * c.permeability * c.surface_tension / (c.viscosity * c.grain_radius);
        const double hl = c.distance > 0 ? c.rise / c.distance : 0.0;
        const double b = c.permeability * c.density * c.gravity * hl / c.viscosity;
        const double s1 = advance_penetration(c.penetration, a, b, c.dt);
        c.new_penetration = std::max(c.new_penetration, s1);
        c.flow += c.area * (s1 - c.penetration);
    }
};

/// The first contact of a fluid (liquid or suspension) particle with a dry particle leaves
/// `adhesion_volume` on it, however short the contact (what sticks to the surface; essential
/// for viscous liquids).
struct first_contact_adhesion {
    static constexpr const char* name = "first_contact_adhesion";
    static void apply(contact& c) {
        if (c.giver_is_fluid && c.receiver_solid && !c.receiver_wetted) c.flow += c.p->adhesion_volume;
    }
};

/// Eq. (2): V_ex = V_min (gammadot / gammadot_ref) dt x. It is swapped both ways (mixing the
/// compositions), and where the saturations differ it also flows from the wetter to the drier
/// particle (the scene's limiter keeps that from overshooting the receiver's capacity).
struct shear_exchange {
    static constexpr const char* name = "shear_exchange";
    static void apply(contact& c) {
        const double v = c.v_min * (c.shear_rate / c.p->reference_shear_rate) * c.dt * c.p->exchange_fraction;
        if (!(v > 0)) return;
        c.exchange += v;
        if (c.saturation_differs) c.flow += v;
    }
};

/// Compositions equalise between touching wet particles, also at rest: V_min * rate * dt is
/// swapped both ways (no net flow). Two liquids of volumes L1, L2 then approach a common
/// composition as (1 - V dt (1/L1 + 1/L2))^n per step (the test's analytic reference).
struct equalisation {
    static constexpr const char* name = "equalisation";
    static void apply(contact& c) { c.exchange += c.v_min * c.p->equalisation_rate * c.dt; }
};

/// No liquid: a dry scene stores no moisture columns and does no moisture work.
struct none {
    using category = transfer_tag;
    static constexpr bool active = false;
    static constexpr std::size_t constituents = 0;
    using fields = meta::type_list<>;
};

/// K liquid constituents and the transfer laws applied to every wet touching pair.
template <std::size_t K, class... Laws>
struct moisture {
    using category = transfer_tag;
    static constexpr bool active = true;
    static constexpr std::size_t constituents = K;
    using fields = field::moisture<K>;
    static void apply(contact& c) {
        c.new_penetration = c.penetration;
        (Laws::apply(c), ...);
    }
};

/// The paper's model: the three laws of section 3 and the equalisation of Figure 4.
template <std::size_t K>
using paper_model = moisture<K, washburn_darcy, first_contact_adhesion, shear_exchange, equalisation>;

}  // namespace wetdem::transfer
