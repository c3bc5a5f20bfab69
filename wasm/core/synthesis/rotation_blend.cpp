// Rotations blended as rotations (issue #15, item 1): see detail/rotation_blend.hpp.
#include "detail/rotation_blend.hpp"

#include "detail/joint_range.hpp"

#include "euler.hpp"
#include "flexion_setting.hpp"
#include "fourier.hpp"
#include "portable_math.hpp"

#include <cmath>
#include <complex>

namespace anechoic::detail {
namespace {

using cd = std::complex<double>;
using portable::kPi;

// Re c_0 + 2 Re sum_k c_k e^{2 pi i k phase} of row `row` (coefficients: channels x (H + 1)).
double rowValue(const Eigen::MatrixXcd& coefficients, int row, const std::vector<cd>& powers) {
    double sum = 0;
    for (int k = 1; k < coefficients.cols(); ++k) sum += (coefficients(row, k) * powers[k]).real();
    return coefficients(row, 0).real() + 2.0 * sum;
}

}  // namespace

void blendRotationChannels(const SynthesisModel& m, const Eigen::VectorXd& e, Eigen::MatrixXcd& coefficients) {
    const int H = m.harmonics;
    const int S = 4 * (H + 1);  // samples per cycle: well above 2H, so the refit is exact for one-hot styles
    std::vector<int> styles;    // the styles in the blend (index into perStyle)
    for (int k = 0; k < m.styleCount(); ++k)
        if (e[k] != 0) styles.push_back(k + 1);
    if (styles.empty()) return;  // neutral: its own cycles
    std::vector<const Joint*> joints;
    for (const Joint& joint : m.skeleton.joints) {
        EulerOrder order;
        std::array<int, 3> columns;
        if (eulerChannels(joint, order, columns)) joints.push_back(&joint);
    }
    std::vector<std::vector<double>> samples(joints.size() * 3, std::vector<double>(S));
    std::vector<cd> powers(H + 1);
    for (int i = 0; i < S; ++i) {
        const cd step = std::polar(1.0, 2.0 * kPi * i / S);
        powers[0] = 1.0;
        for (int k = 1; k <= H; ++k) powers[k] = powers[k - 1] * step;
        for (std::size_t j = 0; j < joints.size(); ++j) {
            EulerOrder order;
            std::array<int, 3> columns;
            eulerChannels(*joints[j], order, columns);
            const auto angles = [&](const Eigen::MatrixXcd& c) {
                return Eigen::Vector3d(rowValue(c, columns[0], powers), rowValue(c, columns[1], powers),
                                       rowValue(c, columns[2], powers));
            };
            const Eigen::Quaterniond neutral = eulerToQuaternion(order, angles(m.perStyle[0].channelCycles));
            Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
            for (int s : styles)
                tangent += e[s - 1] *
                           logMap(neutral.conjugate() * eulerToQuaternion(order, angles(m.perStyle[s].channelCycles)));
            // Written back nearest the Euler blend's angles: the same branch, continuous in the phase.
            const Eigen::Vector3d out = quaternionToEuler(neutral * expMap(tangent), order, angles(coefficients));
            for (int a = 0; a < 3; ++a) samples[3 * j + a][i] = out[a];
        }
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
        EulerOrder order;
        std::array<int, 3> columns;
        eulerChannels(*joints[j], order, columns);
        for (int a = 0; a < 3; ++a) {
            const Spectrum spectrum = realFft(samples[3 * j + a]);
            for (int k = 0; k <= H; ++k) coefficients(columns[a], k) = spectrum[k] / static_cast<double>(S);
            coefficients(columns[a], 0) = coefficients(columns[a], 0).real();
        }
    }
}

}  // namespace anechoic::detail
