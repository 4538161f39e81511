// Time integrators. A step is advance() - forces - finish(). An integrator provides
//   category = integrator_tag, rotating (whether the scene keeps rotational DOF),
//   velocity_lag (how far, in steps, the stored velocity trails the force evaluation),
//   advance(store, dt, hook): move the particles; hook(i) runs on each particle right after it
//     moved (the scene resets its force there and measures its displacement) and advance
//     returns the largest value hook returned (one pass over memory),
//   finish(store, dt): what follows the force evaluation,
//   deferrable_finish: whether finish() is a half kick that the next advance may absorb
//     (advance(store, dt, hook, true) then kicks by the full dt): a run of n steps makes one
//     pass over the particles less per step and synchronises the velocities at its end,
//   advance_part(store, dt, hook, finish_deferred, i0, i1) (optional): advance on the particles
//     [i0, i1) only, on the calling thread, with the same arithmetic; returns the largest value
//     of the hook there (a threaded scene advances each thread's range inside its contact
//     pass: scene::fused_steps).
#pragma once

#include <algorithm>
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

/// The columns kick_drift_range reads and writes (the angular ones null without rotation).
template <class T>
struct kick_drift_columns {
    vec3<T>* x;
    vec3<T>* v;
    const vec3<T>* f;
    const T* im;
    vec3<T>* w = nullptr;
    const vec3<T>* t = nullptr;
    const T* ii = nullptr;
    template <class Store>
    static kick_drift_columns of(Store& s) {
        kick_drift_columns c{s.template data<field::position>(), s.template data<field::velocity>(),
                             s.template data<field::force>(), s.template data<field::inv_mass>()};
        if constexpr (Store::template has<field::angular_velocity>) {
            c.w = s.template data<field::angular_velocity>();
            c.t = s.template data<field::torque>();
            c.ii = s.template data<field::inv_inertia>();
        }
        return c;
    }
};

/// One block of kick_drift: the kick and drift of [i0, i1), then the hook's largest value there.
template <bool Rotating, class T, class Hook>
WETDEM_ALWAYS_INLINE T kick_drift_block(const kick_drift_columns<T>& c, T hk, T hd, const Hook& hook, std::size_t i0,
                                        std::size_t i1) noexcept {
    kick_drift_range<T, Rotating>(i0, i1, hk, hd, c.x, c.v, c.f, c.im, c.w, c.t, c.ii);
    return max_over<T>(i0, i1, hook);
}

/// kick by hk, then drift by hd, then the hook, for every particle; in blocks of 128 that
/// each make one pass of the kick and drift, then one of the hook (both vectorise, and the
/// block is still in cache for the second). The hook is copied (parallel_max_blocks).
template <class Store, class T, class Hook>
T kick_drift(Store& s, T hk, T hd, Hook&& hook) {
    constexpr bool rotating = Store::template has<field::angular_velocity>;
    const auto c = kick_drift_columns<T>::of(s);
    return parallel_max_blocks<T>(s.size(), 128, [=](std::size_t i0, std::size_t i1) {
        return kick_drift_block<rotating>(c, hk, hd, hook, i0, i1);
    });
}

/// kick_drift on [i0, i1) only, on the calling thread, in kick_drift's blocks (multiples of
/// 128: a block from an odd index makes the vector loads straddle cache lines).
template <class Store, class T, class Hook>
T kick_drift_part(Store& s, T hk, T hd, const Hook& hook, std::size_t i0, std::size_t i1) {
    constexpr bool rotating = Store::template has<field::angular_velocity>;
    const auto c = kick_drift_columns<T>::of(s);
    return max_over_blocks<T>(i0, i1, 128, [&](std::size_t a, std::size_t b) {
        return kick_drift_block<rotating>(c, hk, hd, hook, a, b);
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
    template <class Store, class T, class Hook>
    static T advance_part(Store& s, T dt, const Hook& hook, bool finish_deferred, std::size_t i0, std::size_t i1) {
        return detail::kick_drift_part(s, finish_deferred ? dt : T(0.5) * dt, dt, hook, i0, i1);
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
    template <class Store, class T, class Hook>
    static T advance_part(Store& s, T dt, const Hook& hook, bool, std::size_t i0, std::size_t i1) {
        return detail::kick_drift_part(s, dt, dt, hook, i0, i1);
    }
    template <class Store, class T>
    static void finish(Store&, T) {}
};

}  // namespace wetdem::integrate
