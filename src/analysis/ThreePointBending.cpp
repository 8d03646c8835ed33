#include "ThreePointBending.hpp"

namespace icedem {

void ThreePointBending::add(double displacement, double force, long long brokenBonds) {
  d_.push_back(displacement);
  f_.push_back(force);
  if (force > f_[peak_])
    peak_ = f_.size() - 1;
  if (!failed_ && brokenBonds > 0 && f_.size() - 1 > peak_ && force < stopDrop_ * f_[peak_])
    failed_ = true;
}

BendingResult ThreePointBending::result() const {
  BendingResult r;
  if (f_.empty())
    return r;
  r.peakForce = f_[peak_];
  r.displacementAtPeak = d_[peak_];
  r.strength = 3.0 * r.peakForce * span_ / (2.0 * width_ * height_ * height_);
  r.failed = failed_;
  // Elastic slope: least squares over the rising branch between 20% and 60% of the peak (the first
  // 20% holds the onset of contact while the beam settles on its supports under gravity).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t k = 0; k < peak_; ++k) {
    if (f_[k] < 0.2 * r.peakForce || f_[k] > 0.6 * r.peakForce)
      continue;
    sx += d_[k];
    sy += f_[k];
    sxx += d_[k] * d_[k];
    sxy += d_[k] * f_[k];
    ++n;
  }
  const double den = n * sxx - sx * sx;
  if (n >= 3 && den > 0.0)
    r.slope = (n * sxy - sx * sy) / den;
  return r;
}

} // namespace icedem
