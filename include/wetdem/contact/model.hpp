// A contact law composed of slots, fixed order normal -> tangential -> rolling
// (LIGGGHTS' ContactModel, MercuryDPM's Species; held as types, never virtual).
#pragma once

#include <type_traits>

#include "../core/vec3.hpp"
#include "../units/material.hpp"
#include "geometry.hpp"
#include "normal.hpp"
#include "rolling.hpp"
#include "tangential.hpp"

namespace wetdem {
struct contact_law_tag {};
}  // namespace wetdem

namespace wetdem::contact {

/// How dashpots see the relative velocity.
namespace dashpot {
/// The velocity of the integrator as it is (velocity Verlet: the half-step velocity, as in
/// LAMMPS and LIGGGHTS; dashpots lag by dt/2 and restitution errors are first order in dt).
struct as_integrated {
    static constexpr bool extrapolates = false;
};
/// Each contact extrapolates its relative velocity to the force time,
/// v_d = v + lag (v - v_prev) with lag = 1/2 for the mid-step velocity of velocity Verlet and
/// symplectic Euler: second-order dashpots
/// (springs keep the exact mid-step increments). Costs one stored vector per contact.
struct extrapolated {
    static constexpr bool extrapolates = true;
};
}  // namespace dashpot

namespace detail {
struct empty {};

/// A slot's history when the pair's sides swap: its swap_sides(); a slot without history has
/// nothing to change, and a slot with history must say what changes.
template <class S>
void swap_sides(S& s) noexcept {
    if constexpr (requires { s.swap_sides(); }) {
        s.swap_sides();
    } else {
        static_assert(std::is_empty_v<S>, "a slot's state<T> with history needs swap_sides(): how it changes when j owns the pair");
    }
}
}  // namespace detail

template <class Normal, class Tangential = tangential::none, class Rolling = rolling::none,
          class Dashpot = dashpot::extrapolated>
struct model {
    using category = contact_law_tag;
    using normal_slot = Normal;
    using tangential_slot = Tangential;
    using rolling_slot = Rolling;
    using dashpot_velocity = Dashpot;

    /// The law needs angular velocities (friction or rolling resistance couple to rotation).
    static constexpr bool needs_rotation = Tangential::active || Rolling::active;
    /// The law keeps per-contact history (stored aligned with the neighbour list).
    static constexpr bool has_history = Tangential::active || Rolling::active || Dashpot::extrapolates;
    /// Distance beyond touching at which the law still acts (0: dry contact).
    static constexpr double interaction_range = 0.0;

    /// Per-contact history; value-initialised when a contact closes (the list that owns it keeps
    /// a separate `closed` flag per entry, so an open entry never touches its state).
    template <class T>
    struct state {
        [[no_unique_address]] std::conditional_t<Dashpot::extrapolates, vec3<T>, detail::empty> v_prev =
            init_v_prev<T>();
        [[no_unique_address]] typename Tangential::template state<T> t{};
        [[no_unique_address]] typename Rolling::template state<T> r{};
        /// The entry's sides swap (the particles' order changed: j now owns it): every vector
        /// of i relative to j becomes j's relative to i (pair_list::remap).
        void swap_sides() noexcept {
            if constexpr (Dashpot::extrapolates) v_prev = -v_prev;
            detail::swap_sides(t);
            detail::swap_sides(r);
        }
    };

    template <class T>
    struct coefficients {
        typename Normal::template coefficients<T> n;
        [[no_unique_address]] typename Tangential::template coefficients<T> t;
        [[no_unique_address]] typename Rolling::template coefficients<T> r;
    };

    /// Validating compile step: materials and interaction -> SI coefficients in precision T.
    template <class T>
    static coefficients<T> compile(const material_si& a, const material_si& b,
                                   const interaction& p) {
        const pair_elastic pe = effective(a, b);
        coefficients<T> c{};
        c.n = Normal::template compile<T>(pe, p);
        c.t = Tangential::template compile<T, Normal>(pe, p);
        c.r = Rolling::template compile<T, Normal>(pe, p);
        return c;
    }

    /// The contact law: a pure function of the contact kinematics and its own history.
    /// `lag` is how far the integrator's velocity trails the force time, in steps (1/2 for
    /// velocity Verlet and symplectic Euler); `fresh` is true on the first step of a contact
    /// (its state was just value-initialised).
    template <class T>
    WETDEM_ALWAYS_INLINE static pair_force<T> evaluate(const pair_kinematics<T>& k,
                                                       const coefficients<T>& c, state<T>& s,
                                                       T dt, T lag = T(0.5),
                                                       bool fresh = false) noexcept {
        vec3<T> vd = k.v_rel;  // velocity the dashpots see
        if constexpr (Dashpot::extrapolates) {
            const T w = fresh ? T(0) : lag;
            vd += w * (k.v_rel - s.v_prev);
            s.v_prev = k.v_rel;
        } else {
            (void)lag;
            (void)fresh;
        }
        const T vn_d = dot(vd, k.normal);
        const normal_response<T> nr = Normal::force(k.overlap, vn_d, k.r_eff, k.m_eff, c.n);
        pair_force<T> out;
        if constexpr (Tangential::active) {
            const vec3<T> vt = k.v_rel - dot(k.v_rel, k.normal) * k.normal;
            const vec3<T> vt_d = vd - vn_d * k.normal;
            out.tangential = Tangential::force(k.normal, vt, vt_d, nr, c.t, s.t, dt);
            out.force = nr.fn * k.normal + out.tangential;
        } else {
            out.tangential.setZero();
            out.force = nr.fn * k.normal;
        }
        if constexpr (Rolling::active)
            out.rolling = Rolling::torque(k.normal, k.w_rel, k.r_eff, nr, c.r, s.r, dt);
        else
            out.rolling.setZero();
        return out;
    }

    template <class T>
    static double elastic_energy(double overlap, double r_eff, const coefficients<T>& c) {
        return Normal::elastic_energy(overlap, r_eff, c.n);
    }

private:
    template <class T>
    static auto init_v_prev() {
        if constexpr (Dashpot::extrapolates)
            return vec3<T>(vec3<T>::Zero());
        else
            return detail::empty{};
    }
};

/// Hertz normal + Mindlin tangential spring with Coulomb limit (+ optional rolling resistance).
template <class Rolling = rolling::none>
using hertz_mindlin = model<normal::hertz, tangential::coulomb_spring, Rolling>;
/// Frictionless Hertz: no history, no rotation.
using hertz = model<normal::hertz>;
/// Linear spring-dashpot with Cundall-Strack tangential spring (+ optional rolling resistance).
template <class Rolling = rolling::none>
using linear_spring_dashpot = model<normal::linear, tangential::coulomb_spring, Rolling>;
/// Frictionless linear spring-dashpot.
using linear_frictionless = model<normal::linear>;

}  // namespace wetdem::contact
