// Tangential contact slots. A tangential slot provides
//   static constexpr bool active
//   state<T>            per-contact history (zero-initialised; reset when the contact opens);
//                       with history, its swap_sides() turns it to j's side (the particles'
//                       order changed and j owns the entry now)
//   coefficients<T>, compile(...)
//   force(normal, vt, normal_response, c, state, dt) -> tangential force on i
#pragma once

#include <cmath>

#include "../core/vec3.hpp"
#include "../units/material.hpp"
#include "geometry.hpp"

namespace wetdem::contact::tangential {

/// Frictionless contacts: no tangential force, no history, no rotation needed.
struct none {
    static constexpr bool active = false;
    template <class T>
    struct state {};
    template <class T>
    struct coefficients {};
    template <class T, class Normal>
    static coefficients<T> compile(const pair_elastic&, const interaction&) {
        return {};
    }
};

/// Elastic tangential spring with history, viscous damping and a Coulomb limit:
///   xi += v_t dt (xi kept in the current tangent plane, its length preserved),
///   F_t = -k_t xi - gamma_t v_d,  |F_t| <= mu F_n  (on sliding xi = -F_t / k_t: the spring carries the limit),
/// v_t the mid-step tangential velocity, v_d the one the dashpot sees (see dashpot::).
/// With the Hertz normal slot k_t = 8 G* a (Mindlin no-slip), with the linear slot k_t = ratio k_n;
/// either way k_t / k_n is a constant of the material pair. gamma_t = gamma_n sqrt(k_t / k_n)
/// (the normal damping ratio).
struct coulomb_spring {
    static constexpr bool active = true;
    template <class T>
    struct state {
        vec3<T> spring = vec3<T>::Zero();  ///< displacement of i's contact point relative to j's
        /// The pair's sides swap (j now owns the entry): the spring is j's relative to i.
        void swap_sides() noexcept { spring = -spring; }
    };
    template <class T>
    struct coefficients {
        T kt_ratio;  ///< k_t / k_n
        T gt_ratio;  ///< gamma_t / gamma_n = sqrt(k_t / k_n)
        T friction;  ///< mu
    };
    template <class T, class Normal>
    static coefficients<T> compile(const pair_elastic& pe, const interaction& p) {
        const double r = Normal::tangential_stiffness_ratio(pe, p);
        return {T(r), T(std::sqrt(r)), T(p.friction)};
    }

    template <class T>
    WETDEM_ALWAYS_INLINE static vec3<T> force(const vec3<T>& n, const vec3<T>& vt,
                                              const vec3<T>& vt_d, const normal_response<T>& nr,
                                              const coefficients<T>& c, state<T>& s,
                                              T dt) noexcept {
        vec3<T>& xi = s.spring;
        rotate_into_plane(xi, n);
        xi += vt * dt;
        const T kt = c.kt_ratio * nr.stiffness;
        const T gt = c.gt_ratio * nr.damping;
        vec3<T> ft = -kt * xi - gt * vt_d;
        const T limit = c.friction * nr.fn;
        const T f2 = norm2(ft);
        // sliding (branch-free): scale the force onto the Coulomb limit; the spring then holds
        // the Coulomb force alone (a spring that also absorbed the dashpot would point against
        // the slip once the dashpot exceeds mu F_n)
        const bool slide = f2 > limit * limit;
        const T scale = limit / std::sqrt(f2 == T(0) ? T(1) : f2);
        const T keep = slide ? scale : T(1);
        ft *= keep;
        const T sk = slide ? T(-1) / kt : T(0);
        const T ok = slide ? T(0) : T(1);
        xi = ok * xi + sk * ft;
        return ft;
    }
};

}  // namespace wetdem::contact::tangential
