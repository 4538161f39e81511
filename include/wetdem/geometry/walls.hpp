// Analytic walls: infinite planes and cylinders (particles inside or outside), each with a
// material and a prescribed rigid motion. A wall shape provides, in its current pose,
//   distance(x): signed distance of a point from the surface, positive on the particle side,
//   normal(x):   unit normal at the nearest surface point, pointing to the particle side.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "../units/vector.hpp"
#include "motion.hpp"

namespace wetdem::geometry {

/// Infinite plane through `point`; particles live on the side `normal` points to.
struct plane {
    units::length_vector point{};
    units::direction normal{};
};

/// Infinite cylinder of `radius` about the line through `point` along `axis`.
struct cylinder {
    enum class side { inside, outside };
    units::length_vector point{};
    units::direction axis{};
    units::length radius{units::length::from_value(0.0)};
    side particles = side::inside;  ///< inside: a drum or bowl; outside: a shaft
};

inline Eigen::Vector3d unit(const units::direction& d, const char* name) {
    const Eigen::Vector3d v = d.si();
    const double n = v.norm();
    if (!(n > 0) || !std::isfinite(n)) throw invalid_parameter(name, n, "(non-zero, finite vectors)");
    return v / n;
}

/// A plane in SI, reference and current pose.
struct plane_si {
    Eigen::Vector3d p0, n0, p, n;
    static plane_si from(const plane& w) {
        plane_si s;
        s.p0 = w.point.si();
        for (int i = 0; i < 3; ++i) check::finite("plane.point", s.p0[i]);
        s.n0 = unit(w.normal, "plane.normal");
        s.p = s.p0;
        s.n = s.n0;
        return s;
    }
    void move_to(const motion_si& m, double t) {
        p = m.point(p0, t);
        n = m.rotation(t) * n0;
    }
    /// Makes the current pose the reference pose (a new motion starts from here).
    void rebase() {
        p0 = p;
        n0 = n;
    }
    /// Largest change of the signed distance of any point of the box [lo, hi] between the pose
    /// `then` and the current pose (exact: the change is linear in the point).
    double shift_bound(const plane_si& then, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
        double worst = 0;
        for (int c = 0; c < 8; ++c) {
            const Eigen::Vector3d x(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]);
            worst = std::max(worst, std::abs((x - p).dot(n) - (x - then.p).dot(then.n)));
        }
        return worst;
    }
    template <class T>
    struct current {
        vec3<T> p, n;
        WETDEM_ALWAYS_INLINE T distance(const vec3<T>& x) const { return dot(vec3<T>(x - p), n); }
        WETDEM_ALWAYS_INLINE vec3<T> normal(const vec3<T>&) const { return n; }
    };
    template <class T>
    current<T> pose() const {
        return {p.cast<T>(), n.cast<T>()};
    }
};

/// A cylinder in SI, reference and current pose.
struct cylinder_si {
    Eigen::Vector3d c0, a0, c, a;
    double radius;
    bool inside;
    static cylinder_si from(const cylinder& w) {
        cylinder_si s;
        s.c0 = w.point.si();
        for (int i = 0; i < 3; ++i) check::finite("cylinder.point", s.c0[i]);
        s.a0 = unit(w.axis, "cylinder.axis");
        s.radius = check::positive("cylinder.radius", units::si_value(w.radius));
        s.inside = w.particles == cylinder::side::inside;
        s.c = s.c0;
        s.a = s.a0;
        return s;
    }
    void move_to(const motion_si& m, double t) {
        c = m.point(c0, t);
        a = m.rotation(t) * a0;
    }
    void rebase() {
        c0 = c;
        a0 = a;
    }
    /// Bound on the change of the distance to the surface of any point of the box [lo, hi]
    /// between the pose `then` and the current one: |c - c'| + 2 |a - a'| max |x - c'|
    /// (zero for a drum turning about its own axis).
    double shift_bound(const cylinder_si& then, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
        const double da = (a - then.a).norm();
        double reach = 0;
        for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3d x(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
            reach = std::max(reach, (x - then.c).norm());
        }
        // moving the axis point along the axis does not move the surface
        const Eigen::Vector3d dc = c - then.c;
        return (dc - dc.dot(a) * a).norm() + 2 * da * reach;
    }
    template <class T>
    struct current {
        vec3<T> c, a;
        T radius;
        bool inside;
        WETDEM_ALWAYS_INLINE vec3<T> radial(const vec3<T>& x) const {
            const vec3<T> d = x - c;
            return d - dot(d, a) * a;
        }
        WETDEM_ALWAYS_INLINE T distance(const vec3<T>& x) const {
            const T rho = radial(x).norm();
            return inside ? radius - rho : rho - radius;
        }
        WETDEM_ALWAYS_INLINE vec3<T> normal(const vec3<T>& x) const {
            const vec3<T> rv = radial(x);
            const T rho = rv.norm();
            if (!(rho > T(0))) return vec3<T>::Zero();  // on the axis: no defined normal
            return (inside ? T(-1) : T(1)) / rho * rv;
        }
    };
    template <class T>
    current<T> pose() const {
        return {c.cast<T>(), a.cast<T>(), T(radius), inside};
    }
};

}  // namespace wetdem::geometry
