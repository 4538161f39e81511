// Per-particle moisture variables (paper section 2): the columns a scene with a transfer policy
// stores, and the moisture state derived from them.
//
// Liquid is stored per constituent as a whole number of `quantum` volumes (int64): a transfer
// subtracts from the giver exactly what the receiver gains, so every constituent's total is
// conserved exactly and no volume can become negative.
#pragma once

#include <array>
#include <cstdint>

#include "../core/fields.hpp"
#include "../core/type_list.hpp"

namespace wetdem::field {

/// Liquid of K constituents, in quanta (see scene::liquid_quantum()).
template <std::size_t K>
struct liquid {
    template <class T>
    using type = std::array<std::int64_t, K>;
    static constexpr const char* name = "liquid_quanta";
};
/// Total liquid volume (m^3), derived from `liquid` after each transfer pass.
WETDEM_SCALAR_FIELD(liquid_volume, T);
/// Radius of the solid core (0 for a liquid particle); `radius` is the outer radius.
WETDEM_SCALAR_FIELD(core_radius, T);
/// Radius of the real grains the particle stands for (cement: micrometres).
WETDEM_SCALAR_FIELD(grain_radius, T);
/// Washburn penetration depth s(t) of liquid into the particle, eq. (1).
WETDEM_SCALAR_FIELD(penetration_depth, T);
/// Largest liquid volume the particle adsorbs (m^3), from the capacity curve.
WETDEM_SCALAR_FIELD(capacity, T);
/// 1 once the particle has had its first contact with liquid (first-contact adhesion).
WETDEM_SCALAR_FIELD(wetted, std::uint8_t);
/// Index of the particle's liquid type (water, cement paste, ...) in the scene's liquid model.
WETDEM_SCALAR_FIELD(liquid_type, std::uint8_t);
/// Liquid volume of a liquid particle when it was added (it is removed once it has given away
/// all but `dissolve_fraction` of it); 0 for solid particles.
WETDEM_SCALAR_FIELD(droplet_volume, T);
/// The moisture state (liquid::state), for output and contact selection.
WETDEM_SCALAR_FIELD(moisture_state, std::uint8_t);
/// Outer radius the particle's core and liquid give, (core^3 + 3 L / 4 pi)^(1/3); `radius`
/// grows towards it at most at `film_growth_speed` (it shrinks at once). Internal.
struct target_radius {
    template <class T>
    using type = T;
    static constexpr const char* name = "target_radius";
    static constexpr bool output = false;
};

template <std::size_t K>
using moisture =
    meta::type_list<liquid<K>, liquid_volume, core_radius, grain_radius, penetration_depth, capacity, wetted,
                    liquid_type, droplet_volume, moisture_state, target_radius>;

}  // namespace wetdem::field

namespace wetdem::liquid {

/// Moisture states of a particle (paper Figure 2).
enum class state : std::uint8_t {
    dry = 0,         ///< solid, no liquid
    moist = 1,       ///< two-layer particle: solid core + liquid film
    suspension = 2,  ///< a fine particle saturated with liquid: behaves as liquid
    liquid = 3,      ///< a liquid particle (water added as particles), no solid core
};

inline const char* name(state s) {
    switch (s) {
        case state::dry: return "dry";
        case state::moist: return "moist";
        case state::suspension: return "suspension";
        case state::liquid: return "liquid";
    }
    return "?";
}

/// The state from the moisture variables: liquid particles have no core; a solid particle is
/// dry without liquid, a suspension when its real grains are fine (below `fine_grain`) and it
/// holds at least `saturation` times its capacity, moist otherwise.
template <class T>
inline state classify(T core, T liquid_volume, T capacity, T grain, T fine_grain, T saturation, T quantum = T(0)) {
    if (core <= T(0)) return state::liquid;
    if (liquid_volume <= T(0)) return state::dry;
    // within one liquid quantum of it: the integer store fills a particle to its capacity rounded
    // down to whole quanta
    if (grain < fine_grain && liquid_volume + quantum >= saturation * capacity) return state::suspension;
    return state::moist;
}

}  // namespace wetdem::liquid
