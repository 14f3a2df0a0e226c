// Small fixed-size linear algebra: Vec3 and Mat3 (column-major meaning: m.col(j) is column j).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace lucent {

template <class T>
struct Vec3 {
    T x{}, y{}, z{};

    constexpr Vec3() = default;
    constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}

    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    constexpr Vec3 operator-() const { return {-x, -y, -z}; }
    constexpr Vec3 operator*(T s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3 operator/(T s) const { return {x / s, y / s, z / s}; }
    constexpr Vec3& operator+=(const Vec3& o) { return *this = *this + o; }
    constexpr Vec3& operator-=(const Vec3& o) { return *this = *this - o; }
    constexpr Vec3& operator*=(T s) { return *this = *this * s; }
    constexpr bool operator==(const Vec3&) const = default;
};

using Vec3d = Vec3<double>;
using Vec3f = Vec3<float>;
using Vec3i = Vec3<std::int64_t>;

template <class T>
constexpr Vec3<T> operator*(T s, const Vec3<T>& v) {
    return v * s;
}
template <class T>
constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
constexpr Vec3<T> cwiseMul(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <class T>
T length(const Vec3<T>& v) {
    return std::sqrt(dot(v, v));
}
template <class T>
Vec3<T> normalize(const Vec3<T>& v) {
    T len = length(v);
    return len > T(0) ? v / len : v;
}
inline Vec3d toDouble(const Vec3i& v) {
    return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
}

// 3x3 matrix stored row-major: m[r][c].
struct Mat3 {
    std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

    static Mat3 identity() { return {}; }
    static Mat3 fromColumns(const Vec3d& c0, const Vec3d& c1, const Vec3d& c2);
    static Mat3 diagonal(const Vec3d& d);

    Vec3d col(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
    Vec3d row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
    void setCol(int c, const Vec3d& v) {
        m[0][c] = v.x;
        m[1][c] = v.y;
        m[2][c] = v.z;
    }

    Vec3d operator*(const Vec3d& v) const {  // inline: on the renderer's per-ray path
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    Mat3 operator*(const Mat3& o) const;
    bool operator==(const Mat3&) const = default;

    Mat3 transposed() const;
    double determinant() const;
    // Inverse; the caller must make sure the matrix is not singular (determinant() != 0).
    Mat3 inverse() const;
};

// Affine map p' = linear * p + translation.
struct Affine3 {
    Mat3 linear;
    Vec3d translation;

    Vec3d apply(const Vec3d& p) const { return linear * p + translation; }
    Vec3d applyToVector(const Vec3d& v) const { return linear * v; }
    Affine3 inverse() const;
    Affine3 operator*(const Affine3& o) const {
        return {linear * o.linear, linear * o.translation + translation};
    }
};

// Axis-aligned box [lower, upper].
struct Box3 {
    Vec3d lower{0, 0, 0};
    Vec3d upper{0, 0, 0};
    Vec3d center() const { return (lower + upper) * 0.5; }
    Vec3d extent() const { return upper - lower; }
};

}  // namespace lucent
