// Time integrators. A step is advance() - forces - finish(). An integrator provides
//   category = integrator_tag, rotating (whether the scene keeps rotational DOF),
//   velocity_lag (how far, in steps, the stored velocity trails the force evaluation),
//   advance(store, dt, hook): move the particles; hook(i) runs on each particle right after it
//     moved (the scene resets its force there and measures its displacement) and advance
//     returns the largest value hook returned (one pass over memory),
//   finish(store, dt): what follows the force evaluation,
//   deferrable_finish: whether finish() is a half kick that the next advance may absorb
//     (advance(store, dt, hook, true) then kicks by the full dt): a run of n steps makes one
//     pass over the particles less per step and synchronises the velocities at its end.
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
/// kick by hk, then drift by hd, then the hook, for every particle
template <class Store, class T, class Hook>
T kick_drift(Store& s, T hk, T hd, Hook&& hook) {
    auto* x = s.template data<field::position>();
    auto* v = s.template data<field::velocity>();
    const auto* f = s.template data<field::force>();
    const auto* im = s.template data<field::inv_mass>();
    if constexpr (Store::template has<field::angular_velocity>) {
        auto* w = s.template data<field::angular_velocity>();
        const auto* t = s.template data<field::torque>();
        const auto* ii = s.template data<field::inv_inertia>();
        return parallel_max<T>(s.size(), [=, &hook](std::size_t i) {
            v[i] += (hk * im[i]) * f[i];
            w[i] += (hk * ii[i]) * t[i];
            x[i] += hd * v[i];
            return hook(i);
        });
    } else {
        return parallel_max<T>(s.size(), [=, &hook](std::size_t i) {
            v[i] += (hk * im[i]) * f[i];
            x[i] += hd * v[i];
            return hook(i);
        });
    }
}

template <class Store, class T>
void kick(Store& s, T h) {
    auto* v = s.template data<field::velocity>();
    const auto* f = s.template data<field::force>();
    const auto* im = s.template data<field::inv_mass>();
    if constexpr (Store::template has<field::angular_velocity>) {
        auto* w = s.template data<field::angular_velocity>();
        const auto* t = s.template data<field::torque>();
        const auto* ii = s.template data<field::inv_inertia>();
        parallel_for(s.size(), [=](std::size_t i) {
            v[i] += (h * im[i]) * f[i];
            w[i] += (h * ii[i]) * t[i];
        });
    } else {
        parallel_for(s.size(), [=](std::size_t i) { v[i] += (h * im[i]) * f[i]; });
    }
}
}  // namespace detail

/// Velocity Verlet (kick-drift-kick): second order, symplectic, forces at the new positions.
/// Velocity-dependent forces see the half-step velocity, as in LAMMPS' nve/sphere (the contact
/// laws' dashpot::extrapolated corrects for that).
template <class Dof = dof::rotating>
struct velocity_verlet {
    using category = integrator_tag;
    static constexpr bool rotating = Dof::value;
    static constexpr double velocity_lag = 0.5;  ///< forces at x(t + dt) see v(t + dt/2)
    static constexpr bool deferrable_finish = true;
    static constexpr const char* name = "velocity_verlet";

    template <class Store, class T, class Hook>
    static T advance(Store& s, T dt, Hook&& hook, bool finish_deferred = false) {
        return detail::kick_drift(s, finish_deferred ? dt : T(0.5) * dt, dt, hook);
    }
    template <class Store, class T>
    static void finish(Store& s, T dt) {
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
    static constexpr double velocity_lag = 0.5;  ///< forces at x(t) see v(t - dt/2)
    static constexpr bool deferrable_finish = false;
    static constexpr const char* name = "symplectic_euler";

    template <class Store, class T, class Hook>
    static T advance(Store& s, T dt, Hook&& hook, bool = false) {
        return detail::kick_drift(s, dt, dt, hook);
    }
    template <class Store, class T>
    static void finish(Store&, T) {}
};

}  // namespace wetdem::integrate
