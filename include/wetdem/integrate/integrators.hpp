// Time integrators. An integrator provides
//   category = integrator_tag, rotating (whether the scene keeps rotational DOF),
//   force_at_end (forces are evaluated at the end-of-step positions),
//   velocity_lag (how far, in steps, the stored velocity trails the force evaluation),
//   first_half(store, dt) before the force computation, second_half(store, dt) after it.
#pragma once

#include <cstddef>

#include "../config.hpp"
#include "../core/fields.hpp"
#include "../core/parallel.hpp"

namespace wetdem {
struct integrator_tag {};
}  // namespace wetdem

namespace wetdem::integrate {

/// Degrees of freedom a scene integrates.
namespace dof {
struct rotating {
    static constexpr bool value = true;
};
struct translating {
    static constexpr bool value = false;
};
}  // namespace dof

namespace detail {
template <class Store, class T>
void kick(Store& s, T h) {
    auto* v = s.template data<field::velocity>();
    const auto* f = s.template data<field::force>();
    const auto* im = s.template data<field::inv_mass>();
    const std::size_t n = s.size();
    parallel_for(n, [=](std::size_t i) { v[i] += (h * im[i]) * f[i]; });
    if constexpr (Store::template has<field::angular_velocity>) {
        auto* w = s.template data<field::angular_velocity>();
        const auto* t = s.template data<field::torque>();
        const auto* ii = s.template data<field::inv_inertia>();
        parallel_for(n, [=](std::size_t i) { w[i] += (h * ii[i]) * t[i]; });
    }
}
template <class Store, class T>
void drift(Store& s, T h) {
    auto* x = s.template data<field::position>();
    const auto* v = s.template data<field::velocity>();
    const std::size_t n = s.size();
    parallel_for(n, [=](std::size_t i) { x[i] += h * v[i]; });
}
}  // namespace detail

/// Velocity Verlet (kick-drift-kick): second order, symplectic, forces at the new positions.
/// Velocity-dependent forces (damping) see the half-step velocity, as in LAMMPS' nve/sphere.
template <class Dof = dof::rotating>
struct velocity_verlet {
    using category = integrator_tag;
    static constexpr bool rotating = Dof::value;
    static constexpr bool force_at_end = true;
    static constexpr double velocity_lag = 0.5;  ///< forces see v(t + dt/2)
    static constexpr const char* name = "velocity_verlet";

    template <class Store, class T>
    static void first_half(Store& s, T dt) {
        detail::kick(s, T(0.5) * dt);
        detail::drift(s, dt);
    }
    template <class Store, class T>
    static void second_half(Store& s, T dt) {
        detail::kick(s, T(0.5) * dt);
    }
};

/// Symplectic (semi-implicit) Euler: v += a(x) dt, then x += v dt. Its positions are those of
/// leapfrog / velocity Verlet; its velocity is the mid-step one (v(t - dt/2) when the force at x(t)
/// is evaluated), so reported velocities and energies are first order in dt.
template <class Dof = dof::rotating>
struct symplectic_euler {
    using category = integrator_tag;
    static constexpr bool rotating = Dof::value;
    static constexpr bool force_at_end = false;
    static constexpr double velocity_lag = 0.5;  ///< forces at x(t) see v(t - dt/2)
    static constexpr const char* name = "symplectic_euler";

    template <class Store, class T>
    static void first_half(Store&, T) {}
    template <class Store, class T>
    static void second_half(Store& s, T dt) {
        detail::kick(s, dt);
        detail::drift(s, dt);
    }
};

}  // namespace wetdem::integrate
