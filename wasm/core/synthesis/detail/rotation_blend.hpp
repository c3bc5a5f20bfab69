// Rotations blended as rotations (issue #15, item 1). The model keeps each style's mean cycle of
// every BVH channel; blending Euler triples linearly is not a rotation blend (equivalent triples,
// axes that interact). For every joint with three distinct rotation channels, on S samples of the
// cycle: q(φ) = q_neutral(φ) exp(sum_k e_k log(q_neutral(φ)^-1 q_k(φ))) (unit quaternions, log
// and exp maps about the neutral's rotation at the same phase), written back as Euler angles in
// the joint's own order nearest the linear blend's (continuous), and refitted to the model's
// harmonics. One-hot styles and neutral give back their own cycles; other channels stay linear.
#pragma once

#include "synthesis.hpp"

#include <Eigen/Core>

namespace anechoic::detail {

// `coefficients`: the linear blend of the channel cycles (channels x (harmonics + 1)); the rows of
// rotation channels are replaced by the rotation blend.
void blendRotationChannels(const SynthesisModel& model, const Eigen::VectorXd& styleValues,
                           Eigen::MatrixXcd& coefficients);

}  // namespace anechoic::detail
