#pragma once
/// \brief Sea-ice material laws of Ji et al. (2015): brine volume (Eq. 6, Frankenstein & Garner
/// 1967) and the brine reduction of the bond strength (Eq. 5).
#include <cmath>
#include <stdexcept>
#include <string>

namespace icedem {

/// \brief Brine volume fraction v_b = S (0.532 + 49.185/|T|) / 1000, S in ppt, T in deg C (< 0).
inline double brineVolumeFraction(double salinityPpt, double temperatureC) {
  if (!(temperatureC < 0.0))
    throw std::invalid_argument("brine volume: temperature must be below 0 deg C, got " + std::to_string(temperatureC));
  if (!(salinityPpt >= 0.0))
    throw std::invalid_argument("brine volume: salinity must be >= 0 ppt, got " + std::to_string(salinityPpt));
  return salinityPpt * (0.532 + 49.185 / std::fabs(temperatureC)) / 1000.0;
}

/// \brief Strength reduction beta = exp(-4.29 sqrt(v_b)) (v_b as a fraction).
inline double brineStrengthReduction(double brineFraction) { return std::exp(-4.29 * std::sqrt(brineFraction)); }

} // namespace icedem
