// The 3-vector of the hot arrays and kernels: three plain scalars, so that the compiler turns
// loops over contacts into SIMD code (Eigen's own packet code inside a 3-vector prevents that).
// It converts implicitly from and to Eigen::Matrix<T, 3, 1>, the vector type of the API,
// geometry and bulk operations (Eigen::Map over a column views it as a 3 x N matrix).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "../config.hpp"

namespace wetdem {

template <class T>
struct vec3 {
    T v[3];

    constexpr vec3() noexcept : v{T(0), T(0), T(0)} {}
    constexpr vec3(T a, T b, T c) noexcept : v{a, b, c} {}
    template <class Derived>
    vec3(const Eigen::MatrixBase<Derived>& e) noexcept  // NOLINT: implicit from Eigen by design
        : v{T(e[0]), T(e[1]), T(e[2])} {}
    operator Eigen::Matrix<T, 3, 1>() const noexcept { return {v[0], v[1], v[2]}; }  // NOLINT
    Eigen::Matrix<T, 3, 1> eigen() const noexcept { return {v[0], v[1], v[2]}; }

    static constexpr vec3 Zero() noexcept { return {}; }
    static constexpr vec3 Constant(T c) noexcept { return {c, c, c}; }
    void setZero() noexcept { v[0] = v[1] = v[2] = T(0); }
    void setConstant(T c) noexcept { v[0] = v[1] = v[2] = c; }

    WETDEM_ALWAYS_INLINE T& operator[](int i) noexcept { return v[i]; }
    WETDEM_ALWAYS_INLINE const T& operator[](int i) const noexcept { return v[i]; }
    WETDEM_ALWAYS_INLINE T& operator[](std::size_t i) noexcept { return v[i]; }
    WETDEM_ALWAYS_INLINE const T& operator[](std::size_t i) const noexcept { return v[i]; }
    T* data() noexcept { return v; }
    const T* data() const noexcept { return v; }

    WETDEM_ALWAYS_INLINE vec3& operator+=(const vec3& o) noexcept {
        v[0] += o.v[0];
        v[1] += o.v[1];
        v[2] += o.v[2];
        return *this;
    }
    WETDEM_ALWAYS_INLINE vec3& operator-=(const vec3& o) noexcept {
        v[0] -= o.v[0];
        v[1] -= o.v[1];
        v[2] -= o.v[2];
        return *this;
    }
    WETDEM_ALWAYS_INLINE vec3& operator*=(T s) noexcept {
        v[0] *= s;
        v[1] *= s;
        v[2] *= s;
        return *this;
    }
    WETDEM_ALWAYS_INLINE vec3& operator/=(T s) noexcept { return *this *= T(1) / s; }

    WETDEM_ALWAYS_INLINE friend vec3 operator+(const vec3& a, const vec3& b) noexcept {
        return {a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]};
    }
    WETDEM_ALWAYS_INLINE friend vec3 operator-(const vec3& a, const vec3& b) noexcept {
        return {a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]};
    }
    WETDEM_ALWAYS_INLINE friend vec3 operator-(const vec3& a) noexcept { return {-a.v[0], -a.v[1], -a.v[2]}; }
    WETDEM_ALWAYS_INLINE friend vec3 operator*(T s, const vec3& a) noexcept {
        return {s * a.v[0], s * a.v[1], s * a.v[2]};
    }
    WETDEM_ALWAYS_INLINE friend vec3 operator*(const vec3& a, T s) noexcept { return s * a; }
    WETDEM_ALWAYS_INLINE friend vec3 operator/(const vec3& a, T s) noexcept {
        return {a.v[0] / s, a.v[1] / s, a.v[2] / s};
    }

    WETDEM_ALWAYS_INLINE T dot(const vec3& o) const noexcept {
        return v[0] * o.v[0] + v[1] * o.v[1] + v[2] * o.v[2];
    }
    WETDEM_ALWAYS_INLINE vec3 cross(const vec3& o) const noexcept {
        return {v[1] * o.v[2] - v[2] * o.v[1], v[2] * o.v[0] - v[0] * o.v[2], v[0] * o.v[1] - v[1] * o.v[0]};
    }
    WETDEM_ALWAYS_INLINE T squaredNorm() const noexcept { return dot(*this); }
    T norm() const noexcept { return std::sqrt(squaredNorm()); }
    vec3 normalized() const noexcept { return *this / norm(); }
    template <class U>
    vec3<U> cast() const noexcept {
        return {U(v[0]), U(v[1]), U(v[2])};
    }
    vec3 cwiseMin(const vec3& o) const noexcept {
        return {std::min(v[0], o.v[0]), std::min(v[1], o.v[1]), std::min(v[2], o.v[2])};
    }
    vec3 cwiseMax(const vec3& o) const noexcept {
        return {std::max(v[0], o.v[0]), std::max(v[1], o.v[1]), std::max(v[2], o.v[2])};
    }
    bool isZero() const noexcept { return v[0] == T(0) && v[1] == T(0) && v[2] == T(0); }
};

static_assert(sizeof(vec3<double>) == 3 * sizeof(double), "vec3 must be three packed scalars");
static_assert(sizeof(vec3<float>) == 3 * sizeof(float), "vec3 must be three packed scalars");

template <class T>
WETDEM_ALWAYS_INLINE T dot(const vec3<T>& a, const vec3<T>& b) noexcept {
    return a.dot(b);
}
template <class T>
WETDEM_ALWAYS_INLINE vec3<T> cross(const vec3<T>& a, const vec3<T>& b) noexcept {
    return a.cross(b);
}
template <class T>
WETDEM_ALWAYS_INLINE T norm2(const vec3<T>& a) noexcept {
    return a.squaredNorm();
}
template <class T>
inline bool all_finite(const vec3<T>& a) noexcept {
    return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

}  // namespace wetdem
