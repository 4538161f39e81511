// Moisture-dependent contacts (paper section 4): which law acts at a contact follows from the
// two particles' moisture states. The set of laws is a policy fixed at compile time:
//   wet_contact::none            dry contacts only (the contact law policy), the default
//   wet_contact::liquid_bridges  plus a liquid bridge (eq. 3) between two solid particles of
//                                which at least one holds liquid, and from such a particle to a
//                                wall; it forms at contact, persists while they separate and
//                                ruptures at the rupture distance
// Selection per pair (no virtual call; a branch on two state bytes):
//   dry-dry                         friction (the dry law) only
//   moist-dry, moist-moist          friction + liquid bridge
//   liquid particle with anything   the dry law only (it is transferring its liquid)
//   suspension-suspension           with wet_contact::bridges_and_suspension: the dry law plus
//                                   the Bingham force of eq. (4) while the outer spheres
//                                   (core + film) overlap; otherwise the dry law only. With
//                                   film_contact::layer the dry law sees the cores only
//                                   (suspension_parameters::films)
//   suspension with anything else   the dry law only
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "../core/error.hpp"
#include "../units/quantities.hpp"
#include "bingham.hpp"
#include "liquid_bridge.hpp"

namespace wetdem {
struct wet_contact_tag {};
}  // namespace wetdem

namespace wetdem::wet_contact {

/// Scene-wide parameters of the bridges (quantities at the API).
struct parameters {
    units::plane_angle contact_angle{0.0 * units::si::radians};  ///< theta, [0, pi/2)
    contact::bridge::force_law law = contact::bridge::force_law::mikami;
    contact::bridge::rupture_law rupture = contact::bridge::rupture_law::lian;
    /// Share of a particle's liquid that its bridges hold. A bridge of particles i and j takes,
    /// when it forms, V = v_i + v_j with v_i = min(share L_i / n_i, share L_i - what i has lent
    /// already), n_i the bridges of i in that step: a particle's bridges together never hold
    /// more than the share. It keeps V while it lasts and gives each side its v back
    /// when it ruptures. The lent liquid stays in the particles' liquid_volume and mass (the
    /// transfer ledger is not changed), but transfer cannot move it (scene::liquid_in_bridges).
    double bridge_share = 0.5;
    /// Lubrication (viscous_bridges): the gap is floored at this fraction of R*.
    double min_gap_ratio = 0.01;
};

/// How two suspension particles meet (Figure 6: core-core and film-film contacts).
///   elastic   the dry law acts on the outer spheres (core + film), so a film-film contact is
///             elastic in the normal direction; eq. (4) acts on the tangential slip only
///   layer     the dry law acts on the cores only (the core-core contact); while the films
///             overlap, eq. (4) acts on the whole relative velocity of the contact points, the
///             layer's shear and its squeeze (gammadot = |v_rel| / h), and is the only force of
///             a film-film contact: the liquid layer has no elastic modulus
enum class film_contact { elastic, layer };

/// The suspension contacts' numerical parameters (the rheology comes from the liquid types).
struct suspension_parameters {
    units::time regularisation{1.0 * units::seconds};  ///< Papanastasiou m (contact/bingham.hpp)
    units::length min_layer{1e-5 * units::metres};     ///< h_min: the layer between cores never thinner
    /// Most suspension contacts on one particle, for the time-step bound.
    double max_contacts = 12;
    film_contact films = film_contact::elastic;
};

struct none {
    using category = wet_contact_tag;
    static constexpr bool active = false;
    static constexpr bool bridges = false;
    static constexpr bool suspension = false;
    static constexpr bool lubrication = false;
};

struct liquid_bridges {
    using category = wet_contact_tag;
    static constexpr bool active = true;
    static constexpr bool bridges = true;
    static constexpr bool suspension = false;
    static constexpr bool lubrication = false;
};

/// Bridges with the viscous forces of their liquid (lubrication), on every bridged pair:
///   normal      F_n = 6 pi eta R*^2 v_n / h              (Reynolds; Adams & Perchard 1985)
///   tangential  F_t = 6 pi eta R* (8/15 ln(R*/h) + 0.9588) v_t   (Goldman, Cox & Brenner 1967)
/// with R* = R1 R2 / (R1 + R2), h the surface gap floored at `min_gap_ratio` R*, eta the mean
/// viscosity of the two liquids, v the relative velocity of the surfaces (opposing it).
struct viscous_bridges {
    using category = wet_contact_tag;
    static constexpr bool active = true;
    static constexpr bool bridges = true;
    static constexpr bool suspension = false;
    static constexpr bool lubrication = true;
};

/// Bridges, and the Bingham law (eq. 4) between suspension particles; the yield stress and
/// plastic viscosity at a contact are the mean of the two particles' liquid types' (the types
/// follow the composition through the liquid model's rule, e.g. the water/cement ratio).
struct bridges_and_suspension {
    using category = wet_contact_tag;
    static constexpr bool active = true;
    static constexpr bool bridges = true;
    static constexpr bool suspension = true;
    static constexpr bool lubrication = false;
};

/// The parameters in SI, validated, with the bridge law (its surface tension is a placeholder:
/// the force is scaled by each contact's own liquid surface tension).
struct parameters_si {
    contact::bridge::liquid_bridge law;
    double share;
    double min_gap_ratio;
    static parameters_si from(const parameters& p) {
        return {contact::bridge::liquid_bridge::from_si(1.0, units::si_value(p.contact_angle), p.law, p.rupture),
                check::open_interval("bridge_share", p.bridge_share, 0.0, 1.0 + 1e-12, "(0, 1]"),
                check::positive("min_gap_ratio", p.min_gap_ratio)};
    }
};

/// Lubrication coefficients (N s/m) of a pair: c_n = 6 pi eta R*^2 / h, c_t = 6 pi eta R* (8/15
/// ln(R*/h) + 0.9588), h floored at ratio R*; the tangential term is kept >= 0.
inline std::pair<double, double> lubrication(double eta, double r_star, double gap, double ratio) noexcept {
    const double h = std::max(gap, ratio * r_star);
    const double cn = 6 * std::numbers::pi * eta * r_star * r_star / h;
    const double ct = 6 * std::numbers::pi * eta * r_star * std::max(0.0, 8.0 / 15.0 * std::log(r_star / h) + 0.9588);
    return {cn, ct};
}

}  // namespace wetdem::wet_contact
