// Non-negative matrix factorisation V ~ W H (W, H >= 0) by hierarchical alternating least
// squares: the paper's step I factorises the power spectra |X_i(w)|^2 ~ sum_j |a_ij|^2 |S_j(w)|^2.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace anechoic {

struct NmfResult {
    Eigen::MatrixXd W;         // rows x rank, >= 0
    Eigen::MatrixXd H;         // rank x cols, >= 0, each row of unit maximum (the scale lives in W)
    double relativeError = 0;  // ||V - W H||_F / ||V||_F
};

// V must be non-negative and finite. Deterministic for a given seed (random start, HALS sweeps).
NmfResult nonNegativeFactorisation(const Eigen::MatrixXd& V, int rank, int iterations, std::uint64_t seed);

}  // namespace anechoic
