// Arithmetic that gives the same bits in every build (native, wasm): trig, log, quaternions, random draws.
//
// The demo corpus must be byte-identical in the native and the wasm build, but std::sin,
// std::log, std::atan2, std::normal_distribution and Eigen's SIMD quaternion product are
// not specified to the last bit (glibc, musl and SSE paths differ). Everything here uses
// only IEEE-754 +, -, *, / and sqrt, which are exactly rounded on every platform.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace anechoic::portable {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// An angle in degrees wrapped to [-180, 180] (std::round is exact, so this is portable too).
inline double wrap180(double degrees) { return degrees - 360.0 * std::round(degrees / 360.0); }

// Accurate to about 1e-16 relative on the arguments the generator uses (|x| < 1e6).
double portableSin(double x);
double portableCos(double x);
double portableAtan2(double y, double x);
double portableAsin(double x);  // x is clamped to [-1, 1]
double portableLog(double x);   // x > 0

struct Vec3 {
    double x = 0, y = 0, z = 0;
};
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }

// Unit quaternion with an explicit, fixed evaluation order.
struct Quat {
    double w = 1, x = 0, y = 0, z = 0;
};
Quat operator*(const Quat& a, const Quat& b);
inline Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Vec3 rotate(const Quat& q, const Vec3& v);
// Rotation by `degrees` about the coordinate axis 0 (X), 1 (Y) or 2 (Z).
Quat axisRotation(int axis, double degrees);

// Intrinsic Z-X-Y Euler angles in degrees: q = Rz(z) * Rx(x) * Ry(y), the order of the
// BVH channels "Zrotation Xrotation Yrotation" under the three.js convention.
struct EulerZxy {
    double z = 0, x = 0, y = 0;
};
EulerZxy toEulerZxy(const Quat& q);

// std::mt19937_64 is specified to the bit; the transforms from its raw draws are ours.
class PortableRandom {
public:
    explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
    double uniform();  // [0, 1), 53 random bits
    double uniform(double low, double high);
    double normal();  // standard normal (polar method)
    double normal(double mean, double sd) { return mean + sd * normal(); }

private:
    std::mt19937_64 engine_;
    bool hasSpare_ = false;
    double spare_ = 0;
};

// Independent seeds for independent streams (actor, take, noise): SplitMix64 of the pair.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace anechoic::portable
