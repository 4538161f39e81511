// 3-vectors for kernels (Eigen fixed size) and small helpers.
#pragma once

#include <Eigen/Core>

#include "../config.hpp"
#include <cmath>

namespace wetdem {

template <class T>
using vec3 = Eigen::Matrix<T, 3, 1>;

template <class T>
WETDEM_ALWAYS_INLINE T dot(const vec3<T>& a, const vec3<T>& b) noexcept {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class T>
WETDEM_ALWAYS_INLINE vec3<T> cross(const vec3<T>& a, const vec3<T>& b) noexcept {
    return vec3<T>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

template <class T>
WETDEM_ALWAYS_INLINE T norm2(const vec3<T>& a) noexcept {
    return dot(a, a);
}

template <class T>
inline bool all_finite(const vec3<T>& a) noexcept {
    return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

}  // namespace wetdem
