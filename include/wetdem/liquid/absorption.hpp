// How a solid material takes up liquid: the intrinsic permeability of eq. (1), its capacity
// curve over the real grain radius (Figure 5) and the real grain radius its particles stand for
// unless a particle says otherwise.
#pragma once

#include <optional>

#include "../core/error.hpp"
#include "../units/quantities.hpp"
#include "capacity.hpp"

namespace wetdem::liquid {

struct absorption {
    units::intrinsic_permeability permeability{};  ///< K of Darcy's law (m^2)
    capacity_curve capacity{};                     ///< adsorbable volume per real grain
    units::length grain_radius{units::length::from_value(0.0)};  ///< default real grain radius
};

struct absorption_si {
    double permeability, grain_radius;
    capacity_curve capacity;
};

inline absorption_si validate(const absorption& a) {
    absorption_si s{};
    s.permeability = check::positive("permeability", a.permeability.si());
    s.grain_radius = check::positive("grain_radius", units::si_value(a.grain_radius));
    if (a.capacity.empty()) throw invalid_parameter("capacity curve points", 0, "[1, inf): give a capacity curve");
    s.capacity = a.capacity;
    return s;
}

}  // namespace wetdem::liquid
