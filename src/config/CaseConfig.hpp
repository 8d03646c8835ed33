#pragma once
/// \brief Plain description of a case, filled from a TOML case file (no Kokkos, no toml++), so
/// that host-only parsing code hands it to the engine.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace icedem {

using Array3 = std::array<double, 3>;

/// \brief Bad input: the message names the key, the value, what is allowed and the position.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The load measure of every case with a structure: wall and structure forces recorded as means
/// over this many seconds (a boxcar over the steps of each record); F0, Fb, Fc and the maxima of
/// Fx and Fz are statistics of these means.
constexpr double kStructureLoadRecord = 1e-3;

struct RunConfig {
  double endTime = 0.1;               ///< simulated time [s]
  double dt = 0.0;                    ///< time step [s]; 0: dt_safety x stable bound
  double dtSafety = 0.35;             ///< fraction of the stable bound used when dt = 0 (see README)
  int sortInterval = 100;             ///< steps between sort-by-cell (0: never)
  double skinRatio = 0.2;             ///< Verlet skin as a fraction of the largest diameter
  double recordInterval = 1e-3;       ///< simulated time between load records [s]
  double progressInterval = 2.0;      ///< wall time between progress lines [s]
  double snapshotInterval = 0.0;      ///< simulated time between particle snapshots [s]; 0: none
  bool kernelTimers = false;          ///< time each labelled kernel (a device fence after each)
  std::string kernelItems = "auto";   ///< work items of the bond and contact kernels (no effect on results)
  std::string closingKernel = "auto"; ///< passes of the closing kernel: auto, reduce, split (no effect on results)
  std::string driftKernel = "fused";  ///< drift: fused (into the closing kernel), separate (no effect on results)
  std::string forcesAhead = "auto";   ///< next step's bonds launched early: auto, on, off (no effect on results)
  std::string foldedClose = "auto";   ///< kernel launched ahead closes the unlisted particles: auto, on, off
  double maxSpeed = 100.0;            ///< a particle faster than this stops the run [m/s]
  double checkpointInterval = 1800.0; ///< wall time between checkpoints [s]; 0: only on SIGINT/SIGTERM
  Array3 gravity{0.0, 0.0, -9.81};
};

struct IceConfig {
  double density = 920.0;     ///< [kg/m^3]
  double diameter = 0.032;    ///< particle diameter [m]
  double youngsModulus = 0.0; ///< [Pa]; > 0: stiffness from the modulus
  double kn = 0.0;            ///< particle normal stiffness [N/m]; > 0: stiffness given directly
  double ksRatio = 0.5;       ///< K_s / K_n (paper: 0.5)
};

struct ContactConfig {
  double muPP = 0.1, ePP = 0.9; ///< particle-particle friction and restitution
  double muWP = 0.1, eWP = 0.3; ///< wall-particle friction and restitution
  std::string model = "linear"; ///< "linear" (the paper's spring-dashpot) or "hertz" (Hertz-Mindlin)
  double poissonRatio = 0.3;    ///< Hertz: Poisson's ratio of the ice
};

struct BondConfig {
  double radiusRatio = 1.0;                 ///< lambda: bond radius = lambda min(ri, rj)
  double sigmaBMax = 0.5e6;                 ///< maximum bond strength [Pa]
  double tauRatio = 1.0;                    ///< tau_b / sigma_b
  double salinity = -1.0;                   ///< [ppt]; < 0: no brine reduction
  double temperature = -1e9;                ///< [deg C]; needed with salinity
  double dampingRatio = -1.0;               ///< bond viscous damping ratio; < 0: that of e_pp
  std::string failureForce = "transmitted"; ///< break test on the "transmitted" (elastic + viscous) or "elastic" force
  std::string normalStress = "signed";      ///< F_n / A "signed" (tension positive) or "absolute" (Eq. 3 as printed)
};

/// The random plate's packing density: the fraction of the sheet's area its particles' equators
/// cover. Dense, below the 2-D random close packing of discs (about 0.84), which the relaxation of
/// a polydisperse packing does not reliably reach; the hexagonal lattice covers 0.907.
constexpr double kPlateRandomAreaFraction = 0.80;

struct PlateConfig {
  bool present = false;
  double length = 1.0, width = 1.0; ///< along x and y [m]
  int layers = 1;                   ///< particle layers through the thickness
  std::string packing =
      "cubic";  ///< "cubic" (square in plane: the model rule), "hex" (triangular) or "random" (one layer)
  int seed = 1; ///< random packing seed
  double polydispersity = 0.1;          ///< random packing: radii uniform in (1 +- p) D / 2
  double bondGapRatio = 0.1;            ///< random packing: bond pairs whose surface gap <= ratio x D
  Array3 origin{0.0, 0.0, 0.0};         ///< lower corner of the plate's particle centres
  std::vector<std::string> fixedEdges;  ///< of "x-", "x+", "y-", "y+"
  std::vector<std::string> drivenEdges; ///< edges whose particles move at drive_velocity
  Array3 driveVelocity{0.0, 0.0, 0.0};  ///< velocity of driven edges [m/s]
  bool floating = false;                ///< start at the floating equilibrium draft (needs [water])
};

/// \brief Sea water below z = level: buoyancy of each sphere's submerged cap, quadratic drag.
struct WaterConfig {
  bool present = false;
  double density = 1025.0; ///< [kg/m^3]
  double level = 0.0;      ///< [m]
  double drag = 0.5;       ///< drag coefficient on the projected area
  Array3 current{0.0, 0.0, 0.0};
};

/// \brief The rigid structure the ice loads: a surface of revolution about a vertical axis through
/// `position` (at the waterline), on a spring-damper per horizontal axis (M, xi, K), towed at
/// `velocity` (HSVA carriage, the spring between carriage and body) or on fixed ground.
struct StructureConfig {
  bool present = false;
  std::string shape = "upward_cone";      ///< cylinder, upward_cone, downward_cone, combined_cone, profile
  double waterlineDiameter = 0.6;         ///< [m]
  double upwardAngle = 61.4;              ///< cone angle from the horizontal [deg]
  double downwardAngle = 45.0;            ///< [deg]
  double columnDiameter = 0.3;            ///< the pile above/below the cones (necks) [m]
  double junction = 0.0;                  ///< combined cone: height of the widest section [m]
  double top = 0.5, bottom = -0.3;        ///< extent of the structure along z [m]
  std::vector<double> profileR, profileZ; ///< shape = "profile": meridian points (z ascending)
  Array3 position{0.0, 0.0, 0.0};
  Array3 velocity{0.0, 0.0, 0.0};                             ///< towing velocity (motion = "towed")
  std::string motion = "towed";                               ///< "towed" or "fixed"
  double mass = 1000.0, dampingRatio = 0.03, stiffness = 1e7; ///< each leg's
  /// A jacket: each leg's axis at position + (leg_x[k], leg_y[k]) [m]; none: one leg at position.
  std::vector<double> legX, legY;
  std::string coupling = "separate"; ///< the legs: "separate" (each on its own spring) or "deck" (one rigid body)
};

/// \brief A box-shaped bonded sample (the bending beam): centres fill [origin, origin + size].
struct BeamConfig {
  bool present = false;
  double length = 0.7, width = 0.07, height = 0.07; ///< along x, y, z [m] (nominal sample size)
  std::string packing = "cubic";                    ///< "cubic" (simple cubic, face bonds) or "random" (dense random)
  int seed = 1;                                     ///< random packing seed
  double bondGapRatio = 0.1;                        ///< random packing: bond pairs whose surface gap <= ratio x D
  double polydispersity = 0.1;                      ///< random packing: radii uniform in (1 +- p) D / 2
};

/// \brief Three-point bending (Ji et al. 2015, Section 3): two support rollers under the beam, a
/// loading roller pushed down at mid-span; the run stops once the beam has failed.
struct BendingConfig {
  bool present = false;
  double span = 0.5;          ///< support distance L0 [m]
  double rollerRadius = 0.02; ///< [m]
  double speed = 0.1;         ///< loading-roller speed [m/s]
  double stopDrop = 0.3;      ///< stop when the load has fallen below this fraction of its peak
};

struct SphereConfig {
  double radius = 0.05, density = 7850.0;
  Array3 position{0.0, 0.0, 0.0}, velocity{0.0, 0.0, 0.0};
};

struct WallConfig {
  std::string name = "wall";
  std::string type = "plane"; ///< "plane" or "cylinder"
  Array3 point{0.0, 0.0, 0.0}, axis{0.0, 0.0, 1.0}, velocity{0.0, 0.0, 0.0};
  double radius = 0.0, halfLength = 0.0;
};

struct CaseConfig {
  std::string path; ///< the case file
  std::string title = "icedem case";
  RunConfig run;
  IceConfig ice;
  ContactConfig contact;
  BondConfig bond;
  PlateConfig plate;
  WaterConfig water;
  StructureConfig structure;
  BeamConfig beam;
  BendingConfig bending;
  std::vector<SphereConfig> spheres;
  std::vector<WallConfig> walls;
};

/// \brief Reads and validates a case file, applying `--set key=value` overrides first.
/// Throws ConfigError on any bad input.
/// The names of the structure's legs, as their walls and record columns: "structure" for one leg,
/// "leg1" ... "legN" for a jacket (whose whole load is "structure").
inline std::vector<std::string> structureLegNames(const StructureConfig &s) {
  if (s.legX.empty())
    return {"structure"};
  std::vector<std::string> names;
  for (size_t k = 0; k < s.legX.size(); ++k)
    names.push_back("leg" + std::to_string(k + 1));
  return names;
}

CaseConfig loadCase(const std::string &path, const std::vector<std::string> &overrides);

/// \brief The fully resolved case as TOML: every parameter with its value, then a [derived]
/// table of (key, value-as-TOML) pairs.
std::string resolvedCaseToml(const CaseConfig &config, const std::vector<std::pair<std::string, double>> &derived);

/// The case-file reference (Markdown): every table and key with its type, default, allowed values
/// and meaning, from the schema the reader checks against (`icedem reference`, docs/case-file.md).
std::string caseFileReference();

} // namespace icedem
