// A batch of suspension pairs (eq. 4) in structure-of-arrays form, like contact_batch.hpp for
// the dry law. The bridge pass gathers up to B pairs of suspension particles whose outer spheres
// overlap (centre difference, relative velocity, spins, radii, core radii, coordination and the
// pair's Bingham parameters transposed into lanes), evaluates them in one loop that the compiler
// vectorises, and scatters forces and torques. Per lane the loop calls
// contact::suspension::layer_force or shear_force (contact/bingham.hpp) with the pair's Bingham
// law; their exponential is the branch-free one there (detail::exp_neg), so nothing in it calls
// libm but sqrt. Always double: the suspension law is evaluated in double at any scene precision.
#pragma once

#include <cstdint>
#include <cmath>

#include "../config.hpp"
#include "../contact/bingham.hpp"
#include "vec3.hpp"

namespace wetdem::detail {

template <bool Rotating, int B = 64>
struct suspension_batch {
    static constexpr int size = B;
    int n = 0;
    alignas(64) std::uint32_t i[B], j[B], e[B];  // rows, partners, list entries
    // inputs: d = x_j - x_i (through the pair's image), v = v_i - v_j (less the image's velocity),
    // spins, outer and core radii, coordination k, the pair's Bingham tau0 and mu_p
    alignas(64) double dx[B], dy[B], dz[B], vx[B], vy[B], vz[B];
    alignas(64) double wi[Rotating ? 3 : 1][B], wj[Rotating ? 3 : 1][B];
    alignas(64) double ri[B], rj[B], ci[B], cj[B], k[B], tau0[B], mu_p[B];
    // outputs: the force on i (j gets -f), the torques on i and j
    alignas(64) double f[3][B], ti[Rotating ? 3 : 1][B], tj[Rotating ? 3 : 1][B];

    bool full() const noexcept { return n == B; }

    /// Every lane: normal n = d/|d|, contact-point velocity v_rel (+ w_i x r_i n + w_j x r_j n),
    /// phi = (c_i^3 + c_j^3) / (r_i^3 + r_j^3), r = 2 r_i r_j / (r_i + r_j), h = max(films -
    /// overlap, h_min), and eq. (4) on v: layer_force (`Layer`, film_contact::layer: the whole
    /// relative velocity) or shear_force (its tangential part).
    template <bool Layer>
    void evaluate(double m, double h_min) noexcept {
        const int cnt = n;
        for (int q = 0; q < cnt; ++q) {
            const double dist = std::sqrt(dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q]);
            const double inv = 1.0 / dist;
            const vec3<double> nrm(dx[q] * inv, dy[q] * inv, dz[q] * inv);  // from i to j
            const double a = ri[q], b = rj[q];
            vec3<double> v(vx[q], vy[q], vz[q]);
            if constexpr (Rotating) {
                v += cross(vec3<double>(wi[0][q], wi[1][q], wi[2][q]), a * nrm) +
                     cross(vec3<double>(wj[0][q], wj[1][q], wj[2][q]), b * nrm);
            }
            const double overlap = a + b - dist;
            const double phi = (ci[q] * ci[q] * ci[q] + cj[q] * cj[q] * cj[q]) / (a * a * a + b * b * b);
            const double rr = contact::suspension::rumpf_radius(a, b);
            const double h = contact::suspension::layer_thickness((a - ci[q]) + (b - cj[q]), overlap, h_min);
            const auto law = contact::suspension::bingham::unchecked(tau0[q], mu_p[q], m);
            const vec3<double> F = Layer ? contact::suspension::layer_force(law, v, rr, h, phi, k[q]).force
                                         : contact::suspension::shear_force(law, nrm, v, rr, h, phi, k[q]).force;
            f[0][q] = F[0];
            f[1][q] = F[1];
            f[2][q] = F[2];
            if constexpr (Rotating) {
                const vec3<double> t1 = cross(a * nrm, F), t2 = cross(b * nrm, F);
                for (int e = 0; e < 3; ++e) {
                    ti[e][q] = t1[e];
                    tj[e][q] = t2[e];
                }
            }
        }
    }
};

}  // namespace wetdem::detail
