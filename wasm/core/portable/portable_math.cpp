#include "portable_math.hpp"

#include <cmath>

namespace anechoic::portable {
namespace {

// pi/2 split so that k * kHalfPiHigh is exact for |k| < 2^20 (Cody-Waite reduction, fdlibm's constants).
constexpr double kHalfPiHigh = 1.57079632673412561417e+00;
constexpr double kHalfPiLow = 6.07710050650619224932e-11;
constexpr double kLn2 = 0.693147180559945309417232121458;

// Taylor series on |r| <= pi/4; the first omitted term is below 1e-17.
double sinPolynomial(double r) {
    const double r2 = r * r;
    double p = 1.0 / 1307674368000.0;  // 1/15!
    p = 1.0 / 6227020800.0 - r2 * p;   // 1/13!
    p = 1.0 / 39916800.0 - r2 * p;     // 1/11!
    p = 1.0 / 362880.0 - r2 * p;       // 1/9!
    p = 1.0 / 5040.0 - r2 * p;         // 1/7!
    p = 1.0 / 120.0 - r2 * p;          // 1/5!
    p = 1.0 / 6.0 - r2 * p;            // 1/3!
    return r - r * r2 * p;
}
double cosPolynomial(double r) {
    const double r2 = r * r;
    double p = 1.0 / 20922789888000.0;  // 1/16!
    p = 1.0 / 87178291200.0 - r2 * p;   // 1/14!
    p = 1.0 / 479001600.0 - r2 * p;     // 1/12!
    p = 1.0 / 3628800.0 - r2 * p;       // 1/10!
    p = 1.0 / 40320.0 - r2 * p;         // 1/8!
    p = 1.0 / 720.0 - r2 * p;           // 1/6!
    p = 1.0 / 24.0 - r2 * p;            // 1/4!
    p = 0.5 - r2 * p;                   // 1/2!
    return 1.0 - r2 * p;
}

// x = k pi/2 + r with |r| <= pi/4; returns k mod 4.
int reduce(double x, double& r) {
    const double k = std::floor(x * (2.0 / kPi) + 0.5);
    r = (x - k * kHalfPiHigh) - k * kHalfPiLow;
    const double quadrant = k - 4.0 * std::floor(k / 4.0);
    return static_cast<int>(quadrant);
}

// atan on [0, 1]: argument reduction and minimax polynomial of fdlibm's s_atan.c
// (Sun Microsystems, freely distributable), accurate to below 1 ulp.
double atanUnit(double x) {
    static const double kHigh[2] = {4.63647609000806093515e-01, 7.85398163397448278999e-01};  // atan(0.5), atan(1)
    static const double kLow[2] = {2.26987774529616870924e-17, 3.06161699786838301793e-17};
    static const double kT[11] = {3.33333333333329318027e-01,  -1.99999999998764832476e-01, 1.42857142725034663711e-01,
                                  -1.11111104054623557880e-01, 9.09088713343650656196e-02,  -7.69187620504482999495e-02,
                                  6.66107313738753120669e-02,  -5.83357013379057348645e-02, 4.97687799461593236017e-02,
                                  -3.65315727442169155270e-02, 1.62858201153657823623e-02};
    int id = -1;
    if (x >= 0.4375) {
        if (x < 0.6875) {
            id = 0;
            x = (2.0 * x - 1.0) / (2.0 + x);
        } else {
            id = 1;
            x = (x - 1.0) / (x + 1.0);
        }
    }
    const double z = x * x, w = z * z;
    const double s1 = z * (kT[0] + w * (kT[2] + w * (kT[4] + w * (kT[6] + w * (kT[8] + w * kT[10])))));
    const double s2 = w * (kT[1] + w * (kT[3] + w * (kT[5] + w * (kT[7] + w * kT[9]))));
    if (id < 0) return x - x * (s1 + s2);
    return kHigh[id] - ((x * (s1 + s2) - kLow[id]) - x);
}

}  // namespace

double portableSin(double x) {
    double r = 0;
    switch (reduce(x, r)) {
        case 0:
            return sinPolynomial(r);
        case 1:
            return cosPolynomial(r);
        case 2:
            return -sinPolynomial(r);
        default:
            return -cosPolynomial(r);
    }
}

double portableCos(double x) {
    double r = 0;
    switch (reduce(x, r)) {
        case 0:
            return cosPolynomial(r);
        case 1:
            return -sinPolynomial(r);
        case 2:
            return -cosPolynomial(r);
        default:
            return sinPolynomial(r);
    }
}

double portableAtan2(double y, double x) {
    if (x == 0.0 && y == 0.0) return 0.0;
    const double ay = std::fabs(y), ax = std::fabs(x);
    double angle = ay <= ax ? atanUnit(ay / ax) : kPi / 2 - atanUnit(ax / ay);  // angle in [0, pi/2]
    if (x < 0) angle = kPi - angle;
    return y < 0 ? -angle : angle;
}

double portableAsin(double x) {
    const double clamped = x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x);
    return portableAtan2(clamped, std::sqrt(1.0 - clamped * clamped));
}

double portableLog(double x) {
    int exponent = 0;
    double m = std::frexp(x, &exponent);  // exact: x = m 2^exponent, m in [0.5, 1)
    if (m < 0.70710678118654752440) {
        m *= 2.0;
        --exponent;
    }
    // log m = 2 atanh(u), |u| <= 0.172.
    const double u = (m - 1.0) / (m + 1.0);
    const double u2 = u * u;
    double p = 1.0 / 21.0;
    for (int n = 19; n >= 1; n -= 2) p = 1.0 / n + u2 * p;
    return 2.0 * u * p + exponent * kLn2;
}

Quat operator*(const Quat& a, const Quat& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Vec3 rotate(const Quat& q, const Vec3& v) {
    // v + w t + q_xyz x t with t = 2 q_xyz x v.
    const double tx = 2.0 * (q.y * v.z - q.z * v.y);
    const double ty = 2.0 * (q.z * v.x - q.x * v.z);
    const double tz = 2.0 * (q.x * v.y - q.y * v.x);
    return {v.x + q.w * tx + (q.y * tz - q.z * ty), v.y + q.w * ty + (q.z * tx - q.x * tz),
            v.z + q.w * tz + (q.x * ty - q.y * tx)};
}

Quat axisRotation(int axis, double degrees) {
    const double half = 0.5 * degrees * kDegree;
    const double s = portableSin(half);
    Quat q{portableCos(half), 0, 0, 0};
    if (axis == 0)
        q.x = s;
    else if (axis == 1)
        q.y = s;
    else
        q.z = s;
    return q;
}

EulerZxy toEulerZxy(const Quat& q) {
    // Rz(a) Rx(b) Ry(c) has R21 = sin b, R01 = -sin a cos b, R11 = cos a cos b, R20 = -cos b sin c, R22 = cos b cos c.
    const double r21 = 2.0 * (q.y * q.z + q.w * q.x);
    const double r01 = 2.0 * (q.x * q.y - q.w * q.z);
    const double r11 = 1.0 - 2.0 * (q.x * q.x + q.z * q.z);
    const double r20 = 2.0 * (q.x * q.z - q.w * q.y);
    const double r22 = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);
    return {portableAtan2(-r01, r11) / kDegree, portableAsin(r21) / kDegree, portableAtan2(-r20, r22) / kDegree};
}

double PortableRandom::uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }

double PortableRandom::uniform(double low, double high) { return low + (high - low) * uniform(); }

double PortableRandom::normal() {
    if (hasSpare_) {
        hasSpare_ = false;
        return spare_;
    }
    // Marsaglia's polar method: a point uniform in the unit disc gives two normals, no trigonometry.
    double x = 0, y = 0, r2 = 0;
    do {
        x = 2.0 * uniform() - 1.0;
        y = 2.0 * uniform() - 1.0;
        r2 = x * x + y * y;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double scale = std::sqrt(-2.0 * portableLog(r2) / r2);
    spare_ = y * scale;
    hasSpare_ = true;
    return x * scale;
}

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace anechoic::portable
