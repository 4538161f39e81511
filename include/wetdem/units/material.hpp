// What users fill in: the solid material of particles and walls, and the interaction of a pair
// of materials. Quantities only; the contact laws validate and convert them once.
#pragma once

#include <optional>
#include <string>

#include "../core/error.hpp"
#include "quantities.hpp"

namespace wetdem {

/// Elastic solid: density, Young's modulus, Poisson ratio.
struct material {
    units::mass_density density{units::mass_density::from_value(0.0)};
    units::youngs_modulus youngs_modulus{};
    double poisson_ratio = 0.3;
    std::string name{};
};

/// How two materials meet: restitution and friction coefficients (dimensionless), optional
/// rolling friction, and for spring laws the normal spring constant.
struct interaction {
    double restitution = 0.5;         ///< normal coefficient of restitution, (0, 1]
    double friction = 0.5;            ///< Coulomb sliding friction coefficient, >= 0
    double rolling_friction = 0.0;    ///< rolling resistance coefficient, >= 0
    std::optional<units::spring_stiffness> normal_stiffness{};  ///< linear law: k_n (N/m)
    double tangential_stiffness_ratio = 2.0 / 7.0;              ///< linear law: k_t / k_n
};

/// Plain SI numbers of a material, validated. Built only by validate().
struct material_si {
    double density, youngs_modulus, poisson_ratio, shear_modulus;
};

inline material_si validate(const material& m) {
    material_si s{};
    s.density = check::positive("density", units::si_value(m.density));
    s.youngs_modulus = check::positive("youngs_modulus", m.youngs_modulus.si());
    s.poisson_ratio = check::open_interval("poisson_ratio", m.poisson_ratio, -1.0, 0.5, "(-1, 0.5)");
    s.shear_modulus = s.youngs_modulus / (2.0 * (1.0 + s.poisson_ratio));
    return s;
}

inline void validate(const interaction& p) {
    check::half_open("restitution", p.restitution, 0.0, 1.0, "(0, 1]");
    check::non_negative("friction", p.friction);
    check::non_negative("rolling_friction", p.rolling_friction);
    if (p.normal_stiffness) check::positive("normal_stiffness", p.normal_stiffness->si());
    check::positive("tangential_stiffness_ratio", p.tangential_stiffness_ratio);
}

/// Effective elastic constants of a pair of materials (Hertz / Mindlin).
struct pair_elastic {
    double e_star;  ///< 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
    double g_star;  ///< 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2
};

inline pair_elastic effective(const material_si& a, const material_si& b) {
    const double ie = (1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                      (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
    const double ig = 2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                      2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus;
    return {1.0 / ie, 1.0 / ig};
}

}  // namespace wetdem
