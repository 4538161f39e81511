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
/// v += hk f/m, w += hk tau/I, x += hd v over [i0, i1), on unaliased arrays (so that it
/// vectorises).
template <class T, bool Rotating>
WETDEM_ALWAYS_INLINE void kick_drift_range(std::size_t i0, std::size_t i1, T hk, T hd, vec3<T>* WETDEM_RESTRICT x,
                                           vec3<T>* WETDEM_RESTRICT v, const vec3<T>* WETDEM_RESTRICT f,
                                           const T* WETDEM_RESTRICT im, vec3<T>* WETDEM_RESTRICT w,
                                           const vec3<T>* WETDEM_RESTRICT t, const T* WETDEM_RESTRICT ii) noexcept {
    for (std::size_t i = i0; i < i1; ++i) {
        const T a = hk * im[i];
        for (int c = 0; c < 3; ++c) v[i][c] += a * f[i][c];
        if constexpr (Rotating) {
            const T b = hk * ii[i];
            for (int c = 0; c < 3; ++c) w[i][c] += b * t[i][c];
        }
        for (int c = 0; c < 3; ++c) x[i][c] += hd * v[i][c];
    }
}

/// kick by hk, then drift by hd, then the hook, for every particle; in blocks of 128 that
/// each make one pass of the kick and drift, then one of the hook (both vectorise, and the
/// block is still in cache for the second). The hook is copied (parallel_max_blocks).
template <class Store, class T, class Hook>
T kick_drift(Store& s, T hk, T hd, Hook&& hook) {
    auto* x = s.template data<field::position>();
    auto* v = s.template data<field::velocity>();
    const auto* f = s.template data<field::force>();
    const auto* im = s.template data<field::inv_mass>();
    constexpr bool rotating = Store::template has<field::angular_velocity>;
    vec3<T>* w = nullptr;
    const vec3<T>* t = nullptr;
    const T* ii = nullptr;
    if constexpr (rotating) {
        w = s.template data<field::angular_velocity>();
        t = s.template data<field::torque>();
        ii = s.template data<field::inv_inertia>();
    }
    return parallel_max_blocks<T>(s.size(), 128, [=](std::size_t i0, std::size_t i1) {
        kick_drift_range<T, rotating>(i0, i1, hk, hd, x, v, f, im, w, t, ii);
        return max_over<T>(i0, i1, hook);
    });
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
