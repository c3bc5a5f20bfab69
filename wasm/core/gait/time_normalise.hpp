// Resampling joint-angle trajectories to a fixed number of samples: one gait cycle (periodic,
// with its start-to-end drift removed so it closes on itself), or a whole clip (not periodic).
#pragma once

#include <functional>
#include <vector>

namespace anechoic {

// The value of a trajectory at a whole frame (in a looping clip, frames past the end wrap).
using FrameSignal = std::function<double(int frame)>;

// Frames start..end of one cycle (end is the next cycle's first frame) to `samples` values at
// phases k / samples, k = 0..samples-1. First the linear drift x(end) - x(start) is removed,
// so the cycle closes; then the cycle's end - start values are interpolated by their
// trigonometric polynomial (exact for band-limited cycles, and periodic by construction).
std::vector<double> normaliseCycle(const FrameSignal& x, int start, int end, int samples = 100,
                                   bool removeDrift = true);

// Rotates a time-normalised cycle so that its sample 0 is the one at `phase` (a fraction of
// the cycle, rounded to the nearest sample): a cycle delimited by the left foot's contacts then
// starts at the right foot's, like every other cycle.
void rotateCycle(std::vector<double>& cycle, double phase);

// The whole clip, frames 0..frameCount-1, to `samples` values at frames k (frameCount-1) /
// (samples-1), k = 0..samples-1, by natural cubic splines: for movements that are not cyclic.
std::vector<double> normaliseClip(const FrameSignal& x, int frameCount, int samples = 100);

}  // namespace anechoic
