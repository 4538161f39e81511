// Quantities at the API. Every physical parameter a user gives is a Boost.Units quantity; the
// kernels see plain SI numbers. Kinds separate quantities that share a dimension (a Young's
// modulus is not a yield stress, a spring stiffness is not a surface tension), as mp-units does.
#pragma once

#include <boost/units/base_units/metric/liter.hpp>
#include <boost/units/cmath.hpp>
#include <boost/units/quantity.hpp>
#include <boost/units/systems/si.hpp>
#include <boost/units/systems/si/prefixes.hpp>
#include <type_traits>

namespace wetdem::units {

namespace si = boost::units::si;
using boost::units::quantity;

using length = quantity<si::length>;
using area = quantity<si::area>;
using volume = quantity<si::volume>;
using mass = quantity<si::mass>;
using time = quantity<si::time>;
using velocity = quantity<si::velocity>;
using acceleration = quantity<si::acceleration>;
using angular_velocity = quantity<si::angular_velocity>;
using mass_density = quantity<si::mass_density>;
using force = quantity<si::force>;
using torque = quantity<si::torque>;
using energy = quantity<si::energy>;
using power = quantity<si::power>;
using pressure = quantity<si::pressure>;
using plane_angle = quantity<si::plane_angle>;
using dynamic_viscosity = quantity<si::dynamic_viscosity>;
using volume_flow = quantity<boost::units::divide_typeof_helper<si::volume, si::time>::type>;

/// A quantity of a named kind: converts from the bare quantity of its dimension, never from
/// another kind of the same dimension.
template <class Kind, class Unit>
class kind_quantity {
public:
    using unit_type = Unit;
    using quantity_type = quantity<Unit>;

    constexpr kind_quantity() = default;
    constexpr kind_quantity(quantity_type q) : q_(q) {}  // NOLINT: implicit by design
    /// From a quantity of the same dimension in another unit (e.g. millimetres, litres).
    template <class Unit2>
        requires(!std::is_same_v<Unit2, Unit> &&
                 std::is_same_v<typename Unit2::dimension_type, typename Unit::dimension_type>)
    kind_quantity(const quantity<Unit2>& q) : q_(quantity_type(q)) {}  // NOLINT
    template <class OtherKind>
    kind_quantity(const kind_quantity<OtherKind, Unit>&) = delete;

    constexpr quantity_type value() const { return q_; }
    /// The value in SI units: the one place where a kind leaves the unit system.
    constexpr double si() const { return q_.value(); }

private:
    quantity_type q_{quantity_type::from_value(0.0)};
};

namespace kind {
struct permeability;
struct viscosity;
struct flow_rate;
struct liquid_volume;
struct youngs_modulus;
struct shear_modulus;
struct yield_stress;
struct spring_stiffness;
struct surface_tension;
struct shear_rate;
}  // namespace kind

using youngs_modulus = kind_quantity<kind::youngs_modulus, si::pressure>;
using yield_stress = kind_quantity<kind::yield_stress, si::pressure>;
using spring_stiffness = kind_quantity<kind::spring_stiffness, si::surface_tension>;
using surface_tension = kind_quantity<kind::surface_tension, si::surface_tension>;
/// Intrinsic permeability K of Darcy's law, an area (si::permeability is the magnetic one).
using intrinsic_permeability = kind_quantity<kind::permeability, si::area>;
using viscosity = kind_quantity<kind::viscosity, si::dynamic_viscosity>;
using flow_rate = kind_quantity<kind::flow_rate, boost::units::divide_typeof_helper<si::volume, si::time>::type>;
using liquid_volume = kind_quantity<kind::liquid_volume, si::volume>;
/// A shear rate (1/s): `10.0 * per_second`; not a frequency or an angular velocity.
using shear_rate = kind_quantity<kind::shear_rate, si::frequency>;

/// SI value of a plain quantity.
template <class Unit>
constexpr double si_value(const quantity<Unit>& q) {
    return q.value();
}
template <class Kind, class Unit>
constexpr double si_value(const kind_quantity<Kind, Unit>& q) {
    return q.si();
}

// Units users need often, spelled once.
inline constexpr auto metres = si::meters;
inline constexpr auto seconds = si::seconds;
inline constexpr auto kilograms_per_cubic_metre = si::kilograms_per_cubic_meter;
inline constexpr auto pascals = si::pascals;
inline constexpr auto newtons_per_metre = si::newtons_per_meter;
inline constexpr auto metres_per_second = si::meters_per_second;
inline constexpr auto metres_per_second_squared = si::meters_per_second_squared;
inline constexpr auto radians_per_second = si::radians_per_second;
inline constexpr auto square_metres = si::square_meters;
inline constexpr auto cubic_metres = si::cubic_meters;
inline constexpr auto pascal_seconds = si::pascals * si::seconds;
inline constexpr auto kilograms = si::kilograms;
/// 1/s, for shear rates: `10.0 * per_second`.
inline constexpr auto per_second = si::hertz;
/// Litres (metric, converts to cubic metres): `0.5 * litres_per_second` is a flow rate.
inline const auto litres = boost::units::metric::liter_base_unit::unit_type();
inline const auto litres_per_second = litres / si::seconds;

}  // namespace wetdem::units
