// A batch of touching particle pairs in structure-of-arrays form. The pair loop gathers up to B
// contacts (positions, velocities, history and coefficients transposed into lanes), evaluates
// the contact law over the batch in one loop that the compiler vectorises (the law itself stays
// a function of one contact), and scatters forces, torques and histories back.
// Vectorisation needs -fno-math-errno (std::sqrt must not set errno); wetdem::native adds it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../contact/geometry.hpp"
#include "vec3.hpp"

namespace wetdem::detail {

/// Number of T in a trivially copyable struct of T (0 for an empty struct).
template <class S, class T>
constexpr int lanes_of() {
    if constexpr (std::is_empty_v<S>) {
        return 0;
    } else {
        static_assert(std::is_trivially_copyable_v<S>, "batched structs must be trivially copyable");
        static_assert(sizeof(S) % sizeof(T) == 0, "batched structs must hold only reals of the scene's precision");
        return int(sizeof(S) / sizeof(T));
    }
}

/// Each thread of a pass fills its own batch, many writes a contact. alignas(4096): a batch
/// holds whole pages, so no other object, another thread's above all, shares a page with it.
/// The scene makes its threads' batches one after the other on the caller's thread, and thread
/// 1's used to share a page with the caller's objects. Its rows on drum10k then took 333-344 us
/// a pass, against 220-225 us for the same rows on one thread; on pages of its own, 243 us
/// (128-byte alignment alone: 308 us; performance.md §3). Most likely the caller's core, when
/// it touched its objects, also fetched neighbouring lines of that page, the batch's among
/// them, and each of thread 1's next writes there had to take its line back.
template <class Law, class T, bool Rotating, bool Stateful, int B = 64>
struct alignas(4096) contact_batch {
    using state_type = typename Law::template state<T>;
    using coefficients_type = typename Law::template coefficients<T>;
    static constexpr int size = B;
    static constexpr int ns = Stateful ? lanes_of<state_type, T>() : 0;
    static constexpr int nc = lanes_of<coefficients_type, T>();

    int n = 0;
    alignas(64) std::uint32_t i[B], j[B], k[B];
    alignas(64) T dx[B], dy[B], dz[B], d2[B], ri[B], rj[B], imi[B], imj[B], fresh[B];
    alignas(64) T vx[B], vy[B], vz[B];
    alignas(64) T wi[Rotating ? 3 : 1][B], wj[Rotating ? 3 : 1][B];
    alignas(64) T st[ns > 0 ? ns : 1][B];
    alignas(64) T co[nc > 0 ? nc : 1][B];
    alignas(64) T f[3][B], ti[Rotating ? 3 : 1][B], tj[Rotating ? 3 : 1][B];

    bool full() const noexcept { return n == B; }

    template <class S, int N>
    WETDEM_ALWAYS_INLINE static void put(T (&soa)[N][B], int q, const S& v) noexcept {
        if constexpr (lanes_of<S, T>() > 0) {
            T tmp[lanes_of<S, T>()];
            std::memcpy(tmp, &v, sizeof(S));
            for (int s = 0; s < lanes_of<S, T>(); ++s) soa[s][q] = tmp[s];
        }
    }
    template <class S, int N>
    WETDEM_ALWAYS_INLINE static S get(const T (&soa)[N][B], int q) noexcept {
        S out{};
        if constexpr (lanes_of<S, T>() > 0) {
            T tmp[lanes_of<S, T>()];
            for (int s = 0; s < lanes_of<S, T>(); ++s) tmp[s] = soa[s][q];
            std::memcpy(&out, tmp, sizeof(S));
        }
        return out;
    }

    void put_state(int q, const state_type& s) noexcept { put(st, q, s); }
    state_type get_state(int q) const noexcept { return get<state_type>(st, q); }
    void zero_state(int q) noexcept {
        for (int s = 0; s < ns; ++s) st[s][q] = T(0);
    }
    void put_coefficients(int q, const coefficients_type& c) noexcept { put(co, q, c); }

    /// Evaluates the law on every lane: geometry from the gathered differences, the law, and
    /// the torques on both bodies. `Uniform`: every lane uses `c0` (one pair of materials).
    template <bool Uniform>
    void evaluate(const coefficients_type& c_in, T dt, T lag) noexcept {
        const coefficients_type c0 = c_in;  // a local copy: no aliasing with the lanes
        const int m = n;
        for (int q = 0; q < m; ++q) {
            const T dist = std::sqrt(d2[q]);
            const T inv = T(1) / dist;
            const T rs = ri[q] + rj[q];
            contact::pair_kinematics<T> kin;
            kin.normal = vec3<T>(dx[q] * inv, dy[q] * inv, dz[q] * inv);
            kin.overlap = std::max(rs - dist, T(0));  // > 0 but for float rounding
            kin.r_eff = ri[q] * rj[q] / rs;
            kin.m_eff = T(1) / (imi[q] + imj[q]);
            const T li = ri[q] - T(0.5) * kin.overlap, lj = rj[q] - T(0.5) * kin.overlap;
            kin.v_rel = vec3<T>(vx[q], vy[q], vz[q]);
            if constexpr (Rotating) {
                const vec3<T> a(wi[0][q], wi[1][q], wi[2][q]), b(wj[0][q], wj[1][q], wj[2][q]);
                kin.v_rel -= cross(vec3<T>(li * a + lj * b), kin.normal);
                kin.w_rel = a - b;
            } else {
                kin.w_rel.setZero();
            }
            state_type s = Stateful ? get<state_type>(st, q) : state_type{};
            const coefficients_type c = Uniform ? c0 : get<coefficients_type>(co, q);
            const contact::pair_force<T> pf = Law::evaluate(kin, c, s, dt, lag, fresh[q] != T(0));
            f[0][q] = pf.force[0];
            f[1][q] = pf.force[1];
            f[2][q] = pf.force[2];
            if constexpr (Rotating) {
                const vec3<T> cn = cross(kin.normal, pf.tangential);
                for (int d = 0; d < 3; ++d) {
                    ti[d][q] = pf.rolling[d] - li * cn[d];
                    tj[d][q] = -(pf.rolling[d] + lj * cn[d]);
                }
            }
            if constexpr (Stateful) put(st, q, s);
        }
    }

    /// Particle-wall lanes: dx,dy,dz hold the wall normal, d2 the distance of the centre from the
    /// surface (the lever arm), ri the radius, imi the inverse mass, v the velocity relative to
    /// the wall surface at the contact point. Outputs f, ti (torque on the particle) and tj (the
    /// rolling torque, which the wall receives with the opposite sign).
    template <bool Uniform>
    void evaluate_wall(const coefficients_type& c_in, const vec3<T>& wall_omega, T dt, T lag) noexcept {
        const coefficients_type c0 = c_in;
        const vec3<T> ww = wall_omega;
        const int m = n;
        for (int q = 0; q < m; ++q) {
            const T dist = d2[q];
            contact::pair_kinematics<T> kin;
            kin.normal = vec3<T>(dx[q], dy[q], dz[q]);
            kin.overlap = std::max(ri[q] - dist, T(0));
            kin.r_eff = ri[q];
            kin.m_eff = T(1) / imi[q];
            kin.v_rel = vec3<T>(vx[q], vy[q], vz[q]);
            if constexpr (Rotating) {
                const vec3<T> a(wi[0][q], wi[1][q], wi[2][q]);
                kin.v_rel -= dist * cross(a, kin.normal);
                kin.w_rel = a - ww;
            } else {
                kin.w_rel.setZero();
            }
            state_type s = Stateful ? get<state_type>(st, q) : state_type{};
            const coefficients_type c = Uniform ? c0 : get<coefficients_type>(co, q);
            const contact::pair_force<T> pf = Law::evaluate(kin, c, s, dt, lag, fresh[q] != T(0));
            f[0][q] = pf.force[0];
            f[1][q] = pf.force[1];
            f[2][q] = pf.force[2];
            if constexpr (Rotating) {
                const vec3<T> cn = cross(kin.normal, pf.tangential);
                for (int d = 0; d < 3; ++d) {
                    ti[d][q] = pf.rolling[d] - dist * cn[d];
                    tj[d][q] = pf.rolling[d];
                }
            }
            if constexpr (Stateful) put(st, q, s);
        }
    }
};

}  // namespace wetdem::detail
