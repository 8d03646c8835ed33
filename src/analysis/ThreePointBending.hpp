#pragma once
/// \brief Three-point bending analysis: load-displacement curve of the loading roller, failure,
/// flexural strength sigma_f = 3 F_max L0 / (2 b h^2) and the elastic slope.
#include <cstddef>
#include <vector>

namespace icedem {

struct BendingResult {
  double peakForce = 0.0;          ///< F_max [N]
  double displacementAtPeak = 0.0; ///< [m]
  double strength = 0.0;           ///< sigma_f [Pa]
  double slope = 0.0;  ///< least-squares dF/dd over 20-60% of F_max before the peak (past the contact onset) [N/m]
  bool failed = false; ///< the load fell below stop_drop x F_max after bonds broke
};

class ThreePointBending {
public:
  /// \param span L0, \param width b, \param height h of the modelled section, \param stopDrop
  /// fraction of the peak under which, once bonds have broken, the beam counts as failed.
  ThreePointBending(double span, double width, double height, double stopDrop)
      : span_(span), width_(width), height_(height), stopDrop_(stopDrop) {}

  /// One sample: roller displacement, roller load (positive pushing the beam), broken bonds so far.
  void add(double displacement, double force, long long brokenBonds);
  bool failed() const { return failed_; }
  BendingResult result() const;

private:
  double span_, width_, height_, stopDrop_;
  std::vector<double> d_, f_;
  size_t peak_ = 0;
  bool failed_ = false;
};

} // namespace icedem
