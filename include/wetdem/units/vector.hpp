// Three-component quantities (positions, velocities...) at the API.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "quantities.hpp"

namespace wetdem::units {

/// Dimensionless components awaiting a unit: `xyz(0, 0, -9.81) * metres_per_second_squared`.
struct xyz {
    double x, y, z;
    xyz(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
};

/// A 3-vector of quantities of one unit, stored as SI doubles.
template <class Unit>
class quantity_vector {
public:
    constexpr quantity_vector() = default;
    quantity_vector(quantity<Unit> x, quantity<Unit> y, quantity<Unit> z)
        : v_(x.value(), y.value(), z.value()) {}
    /// Directions (dimensionless vectors) take plain components: `.normal = xyz(0, 0, 1)`.
    quantity_vector(const xyz& c)  // NOLINT: implicit by design
        requires std::is_same_v<Unit, si::dimensionless>
        : v_(c.x, c.y, c.z) {}
    static quantity_vector from_si(const Eigen::Vector3d& v) {
        quantity_vector q;
        q.v_ = v;
        return q;
    }
    quantity<Unit> x() const { return quantity<Unit>::from_value(v_[0]); }
    quantity<Unit> y() const { return quantity<Unit>::from_value(v_[1]); }
    quantity<Unit> z() const { return quantity<Unit>::from_value(v_[2]); }
    quantity<Unit> operator[](int i) const { return quantity<Unit>::from_value(v_[i]); }
    /// The SI components: the one place where a vector leaves the unit system.
    const Eigen::Vector3d& si() const { return v_; }

private:
    Eigen::Vector3d v_{Eigen::Vector3d::Zero()};
};


template <class Dim, class System>
quantity_vector<boost::units::unit<Dim, System>> operator*(const xyz& c,
                                                          const boost::units::unit<Dim, System>&) {
    return quantity_vector<boost::units::unit<Dim, System>>::from_si(Eigen::Vector3d(c.x, c.y, c.z));
}

using length_vector = quantity_vector<si::length>;
using velocity_vector = quantity_vector<si::velocity>;
using acceleration_vector = quantity_vector<si::acceleration>;
using angular_velocity_vector = quantity_vector<si::angular_velocity>;
using force_vector = quantity_vector<si::force>;
using torque_vector = quantity_vector<si::torque>;
/// A direction (made unit length where it is used).
using direction = quantity_vector<si::dimensionless>;

}  // namespace wetdem::units
