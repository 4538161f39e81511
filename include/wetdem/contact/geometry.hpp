// What a contact law sees of one contact, and what it returns. Built by the scene's pair and
// wall loops; a law is a pure function of these (plus its own per-contact state).
#pragma once

#include <cmath>

#include "../core/vec3.hpp"

namespace wetdem::contact {

/// Kinematics of one contact between particle i and partner j (a particle or a wall).
template <class T>
struct pair_kinematics {
    vec3<T> normal;  ///< unit normal, pointing from j towards i
    T overlap;       ///< r_i + r_j - |x_i - x_j| (> 0 when touching); r_j = inf for walls
    T r_eff;         ///< R* = r_i r_j / (r_i + r_j); r_i for a wall
    T m_eff;         ///< m* = m_i m_j / (m_i + m_j); m_i for a wall
    vec3<T> v_rel;   ///< velocity of i's contact point relative to j's
    vec3<T> w_rel;   ///< omega_i - omega_j (zero when the scene has no rotation)
};

/// Force and torque of one contact on i; j receives the opposite force and the torques the
/// scene derives from `tangential` (-l n x F_t for each body, with its lever arm l).
template <class T>
struct pair_force {
    vec3<T> force;       ///< total force on i
    vec3<T> tangential;  ///< its tangential part
    vec3<T> rolling;     ///< rolling-resistance torque on i (j gets -rolling)
};

/// Normal response passed from the normal slot to the tangential and rolling slots.
template <class T>
struct normal_response {
    T fn;         ///< normal force magnitude along the normal (repulsive > 0)
    T stiffness;  ///< secant normal stiffness k_n = F_elastic / overlap
    T damping;    ///< normal damping coefficient gamma_n (N s/m)
};

/// Keeps a spring history in the current tangent plane: projects out its normal component and
/// restores its length (the contact frame rotated; the stored elastic energy did not change).
/// Branch-free, so that loops over contacts vectorise.
template <class T>
WETDEM_ALWAYS_INLINE void rotate_into_plane(vec3<T>& h, const vec3<T>& n) noexcept {
    const T before = norm2(h);
    h -= dot(h, n) * n;
    const T after = norm2(h);
    h *= std::sqrt(before / (after == T(0) ? T(1) : after));  // h = 0 when after = 0
}

}  // namespace wetdem::contact
