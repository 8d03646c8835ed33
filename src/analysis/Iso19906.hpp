#pragma once
/// \brief ISO 19906 level-ice actions on a cone (Annex A.8.2.4.4), host-only: Croasdale's
/// ride-up and breaking analysis with its 3-D extension (Croasdale, Cammaert & Metge 1994) and
/// Ralston's plasticity method (Ralston 1977). Formulas, sources and defaults: docs/model.md,
/// "ISO 19906 actions".
#include "../config/CaseConfig.hpp"
#include "../io/Json.hpp"

#include <limits>
#include <string>

namespace icedem {

/// The yield-criterion constant y of Ralston's plastic analysis: 2.711 for Tresca's criterion
/// (the value of the standards' closed forms); Johansen's criterion gives 3.422.
constexpr double kRalstonTrescaY = 2.711;

/// \brief Everything both methods take, in SI units.
struct IsoInputs {
  // ice
  double h = 0.0;       ///< ice thickness [m]
  double sigmaF = 0.0;  ///< flexural strength [Pa]
  double E = 0.0;       ///< Young's modulus [Pa]
  double nu = 0.3;      ///< Poisson's ratio
  double rhoI = 920.0;  ///< ice density [kg/m^3]
  double rhoW = 1025.0; ///< water density [kg/m^3]
  double g = 9.81;      ///< [m/s^2]
  // cone
  double alphaDeg = 0.0; ///< cone angle from the horizontal [deg], in (0, 90)
  double D = 0.0;        ///< waterline diameter w [m]
  double DT = 0.0;       ///< top (neck) diameter of the cone face [m], 0 <= D_T < D
  double mu = 0.0;       ///< ice-cone friction
  bool upward = true;    ///< upward cone (ice rides up); false: downward cone (ice pushed down)
  // Croasdale's rubble
  double rubbleHeight = 0.0;       ///< h_r: height of the ride-up and rubble above (below) the waterline [m]
  double porosity = 0.3;           ///< e of the rubble
  double rubbleAngleDeg = 40.0;    ///< theta: the rubble's slope from the horizontal [deg], below alpha
  double rubbleFrictionDeg = 45.0; ///< phi: the rubble's internal friction angle [deg]
  double cohesion = 0.0;           ///< c of the rubble [Pa]
  double muIce = 0.1;              ///< ice-ice friction
  // Ralston's ride-up
  double rideUpThickness = 0.0;    ///< h_r of Ralston: thickness of the ice on the cone face [m]
  double yieldY = kRalstonTrescaY; ///< y of the plastic analysis
};

/// \brief Croasdale's method (ISO 19906 A.8.2.4.4.2): each term [N] and the actions.
struct CroasdaleActions {
  double xi = 0.0;            ///< (sin a + mu cos a) / (cos a - mu sin a)
  double Lc = 0.0;            ///< characteristic length (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4) [m]
  double crackLength = 0.0;   ///< l_c = w + pi^2 L_c / 4 [m]
  double weightDensity = 0.0; ///< rho of the ride-up weight terms: rho_i (upward), rho_w - rho_i (downward)
  double HB = 0.0, HP = 0.0, HR = 0.0, HL = 0.0, HT = 0.0;
  double denominator = 0.0; ///< 1 - H_B / (sigma_f l_c h)
  double FH = 0.0;          ///< horizontal action [N]
  double FV = 0.0;          ///< vertical action F_H / xi [N] (down on an upward cone, up on a downward one)
};

/// \brief Ralston's method (ISO 19906 A.8.2.4.4.3): coefficients and actions.
struct RalstonActions {
  double G = 0.0;                         ///< rho_w g D^2 / (4 sigma_f h)
  double x = 0.0;                         ///< 1 + (3 G + y / 2)^(-1/2): plastic zone radius over the cone's
  double K = 0.0, Ek = 0.0;               ///< complete elliptic integrals of modulus sin(alpha)
  double f = 0.0, gFun = 0.0, hFun = 0.0; ///< the functions f, g, h of alpha and mu
  double A1 = 0.0, A2 = 0.0, A3 = 0.0, A4 = 0.0, B1 = 0.0, B2 = 0.0;
  double weightDensity = 0.0; ///< rho of the ride-up terms: rho_w (upward, as printed), rho_w - rho_i (downward)
  double FHBreaking = 0.0;    ///< [A1 sigma_f h^2 + A2 rho_w g h D^2] A4
  double FHRideUp = 0.0;      ///< A3 rho g h_r (D^2 - D_T^2) A4
  double FH = 0.0;            ///< horizontal action [N]
  double FV = 0.0;            ///< vertical action [N] (down on an upward cone, up on a downward one)
};

/// Throws ConfigError for inputs outside the formulas' range (alpha not in (0, 90) deg, a
/// non-positive thickness, strength, modulus or diameter, D_T outside [0, D), a cone that locks
/// the ice, a rubble angle not below the cone angle, ...).
void checkIsoInputs(const IsoInputs &in);
/// Croasdale's method; checks the inputs first.
CroasdaleActions croasdaleActions(const IsoInputs &in);
/// Ralston's method; checks the inputs first.
RalstonActions ralstonActions(const IsoInputs &in);

/// Values that override what a case gives (NaN: take the case's, or the default).
struct IsoOverrides {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  double flexuralStrength = unset;  ///< [Pa]
  double rubbleHeight = unset;      ///< Croasdale's h_r [m]
  double rideUpThickness = unset;   ///< Ralston's h_r [m]
  double porosity = unset;          ///< e
  double rubbleAngleDeg = unset;    ///< theta [deg]
  double rubbleFrictionDeg = unset; ///< phi [deg]
  double cohesion = unset;          ///< c [Pa]
};

/// \brief A case's ice and cone as the methods' inputs, with where the derived values came from.
struct IsoCase {
  IsoInputs in;
  std::string shape;          ///< upward_cone or downward_cone
  std::string strengthSource; ///< how sigma_f was found
  std::string modulusSource;  ///< how E was found
  std::string rubbleSource;   ///< how Croasdale's h_r was found
  std::string rideUpSource;   ///< how Ralston's h_r was found
  double faceHeight = 0.0;    ///< height (depth) of the cone face from the waterline to D_T [m]
};

/// sigma_f / sigma_b of a lattice sheet (`packing` "cubic" or "hex", `layers` layers of spheres
/// through the thickness, bond radius ratio lambda, K_s / K_n = ksRatio): 6 m_f / h^2, m_f the
/// moment per width at which the outer layer's bonds along x reach sigma_b, from the lattice's
/// rigidity D = sum over layers (C11 z^2 + the bonds' own bending). Square: 3 pi lambda^3 / 16 for
/// one layer, pi (4 n^2 - 1) / (16 n^2) for n (lambda 1; two: 15 pi / 64). Hexagonal: sqrt(3)
/// times the square one for one layer (K_s / K_n 0.5), 27 sqrt(3) pi / 128 for two. Derivations
/// in tests/FloatingPlateTest.cpp, which checks that those sheets break at them.
double latticeFlexuralFactor(const std::string &packing, int layers, double lambda, double ksRatio);

/// The flexural strength of the case's sheet [Pa]: the bond strength (brine-reduced where the
/// case gives a salinity) times latticeFlexuralFactor. Throws ConfigError for a sheet whose
/// strength has no such formula (random packing, no plate). `source` gets a one-line account.
double sheetFlexuralStrength(const CaseConfig &c, std::string *source = nullptr);

/// The inputs of both methods from a case with an upward or downward cone. Throws ConfigError
/// for a case without one, or a value outside the formulas' range.
IsoCase isoCaseInputs(const CaseConfig &c, const IsoOverrides &overrides = {});

/// Adds iso_croasdale_FH_N, iso_croasdale_FV_N, iso_ralston_FH_N, iso_ralston_FV_N and
/// iso_flexural_strength_Pa for a case with an upward or downward cone (the defaults of
/// isoCaseInputs); a case without one gets no key, one whose values the methods cannot take gets
/// iso_skipped with the reason.
void addIsoActions(JsonObject &out, const CaseConfig &c);

} // namespace icedem
