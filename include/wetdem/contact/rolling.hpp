// Rolling-resistance slots. A rolling slot provides active, state<T>, coefficients<T>,
// compile(...) and torque(normal, w_rel, r_eff, normal_response, c, state, dt) -> torque on i;
// a state<T> with history has swap_sides() (the entry now owned by j, see tangential.hpp).
#pragma once

#include <cmath>

#include "../core/vec3.hpp"
#include "../units/material.hpp"
#include "geometry.hpp"

namespace wetdem::contact::rolling {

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

/// Elastic-plastic spring-dashpot rolling resistance without the dashpot ("EPSD2", Ai et al.
/// 2011, Powder Technol. 206:269): M_r += -k_r w_roll dt, k_r = 2.25 k_n mu_r^2 R*^2,
/// |M_r| <= mu_r R* F_n; w_roll is the relative rotation rate normal to the contact normal.
struct epsd {
    static constexpr bool active = true;
    template <class T>
    struct state {
        vec3<T> moment = vec3<T>::Zero();  ///< the rolling moment on i
        /// The pair's sides swap (j now owns the entry): the moment on j is the opposite one.
        void swap_sides() noexcept { moment = -moment; }
    };
    template <class T>
    struct coefficients {
        T mu_r;
    };
    template <class T, class Normal>
    static coefficients<T> compile(const pair_elastic&, const interaction& p) {
        return {T(p.rolling_friction)};
    }

    template <class T>
    WETDEM_ALWAYS_INLINE static vec3<T> torque(const vec3<T>& n, const vec3<T>& w_rel, T r_eff,
                                               const normal_response<T>& nr,
                                               const coefficients<T>& c, state<T>& s,
                                               T dt) noexcept {
        vec3<T>& m = s.moment;
        rotate_into_plane(m, n);
        const vec3<T> w_roll = w_rel - dot(w_rel, n) * n;
        const T kr = T(2.25) * nr.stiffness * c.mu_r * c.mu_r * r_eff * r_eff;
        m -= kr * dt * w_roll;
        const T limit = c.mu_r * r_eff * nr.fn;
        const T m2 = norm2(m);
        const T scale = limit / std::sqrt(m2 == T(0) ? T(1) : m2);
        m *= (m2 > limit * limit) ? scale : T(1);
        return m;
    }
};

}  // namespace wetdem::contact::rolling
