// ISO 19906 (Annex A.8.2.4.4) level-ice actions on a cone: Croasdale's and Ralston's methods.
// Each formula below names its source; docs/model.md ("ISO 19906 actions") lists them all.
#include "Iso19906.hpp"

#include "../physics/IceMaterial.hpp"

#include <cmath>
#include <sstream>

namespace icedem {

namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double deg) { return deg * kPi / 180.0; }

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void require(bool ok, const std::string &what) {
  if (!ok)
    throw ConfigError("iso: " + what);
}

} // namespace

void checkIsoInputs(const IsoInputs &in) {
  require(std::isfinite(in.alphaDeg) && in.alphaDeg > 0.0 && in.alphaDeg < 90.0,
          "cone angle alpha = " + num(in.alphaDeg) + " deg; allowed: 0 < alpha < 90 (from the horizontal)");
  require(in.h > 0.0 && std::isfinite(in.h), "ice thickness h = " + num(in.h) + " m; allowed: > 0");
  require(in.sigmaF > 0.0 && std::isfinite(in.sigmaF),
          "flexural strength sigma_f = " + num(in.sigmaF) + " Pa; allowed: > 0");
  require(in.E > 0.0 && std::isfinite(in.E), "Young's modulus E = " + num(in.E) + " Pa; allowed: > 0");
  require(in.nu >= 0.0 && in.nu < 0.5, "Poisson's ratio nu = " + num(in.nu) + "; allowed: 0 <= nu < 0.5");
  require(in.rhoI > 0.0 && in.rhoW > in.rhoI, "densities rho_i = " + num(in.rhoI) + ", rho_w = " + num(in.rhoW) +
                                                  " kg/m^3; allowed: 0 < rho_i < rho_w (floating ice)");
  require(in.g > 0.0 && std::isfinite(in.g), "gravity g = " + num(in.g) + " m/s^2; allowed: > 0");
  require(in.D > 0.0 && std::isfinite(in.D), "waterline diameter w = " + num(in.D) + " m; allowed: > 0");
  require(in.DT >= 0.0 && in.DT < in.D,
          "top diameter D_T = " + num(in.DT) + " m; allowed: 0 <= D_T < w = " + num(in.D));
  require(in.mu >= 0.0 && std::isfinite(in.mu), "ice-cone friction mu = " + num(in.mu) + "; allowed: >= 0");
  require(in.muIce >= 0.0 && std::isfinite(in.muIce), "ice-ice friction = " + num(in.muIce) + "; allowed: >= 0");
  const double a = radians(in.alphaDeg);
  // xi's denominator: the ice must slide up (down) the face, not lock on it.
  require(std::cos(a) - in.mu * std::sin(a) > 0.0,
          "mu = " + num(in.mu) + " at alpha = " + num(in.alphaDeg) +
              " deg locks the ice on the face (cos alpha - mu sin alpha <= 0); allowed: mu < 1 / tan alpha");
  // H_T's denominator: the blocks turned at the top slide off.
  require(std::sin(a) - in.mu * std::cos(a) > 0.0,
          "mu = " + num(in.mu) + " at alpha = " + num(in.alphaDeg) +
              " deg holds the turned blocks (sin alpha - mu cos alpha <= 0); allowed: mu < tan alpha");
  require(in.rubbleHeight >= 0.0 && std::isfinite(in.rubbleHeight),
          "rubble height h_r = " + num(in.rubbleHeight) + " m; allowed: >= 0");
  require(in.porosity >= 0.0 && in.porosity < 1.0, "rubble porosity e = " + num(in.porosity) + "; allowed: 0 <= e < 1");
  require(in.rubbleAngleDeg > 0.0 && in.rubbleAngleDeg < in.alphaDeg,
          "rubble angle theta = " + num(in.rubbleAngleDeg) + " deg; allowed: 0 < theta < alpha = " + num(in.alphaDeg) +
              " deg");
  require(in.rubbleFrictionDeg >= 0.0 && in.rubbleFrictionDeg < 90.0,
          "rubble friction angle phi = " + num(in.rubbleFrictionDeg) + " deg; allowed: 0 <= phi < 90");
  require(in.cohesion >= 0.0 && std::isfinite(in.cohesion),
          "rubble cohesion c = " + num(in.cohesion) + " Pa; allowed: >= 0");
  require(in.rideUpThickness >= 0.0 && std::isfinite(in.rideUpThickness),
          "ride-up thickness h_r = " + num(in.rideUpThickness) + " m; allowed: >= 0");
  require(in.yieldY > 0.0, "yield constant y = " + num(in.yieldY) + "; allowed: > 0");
}

CroasdaleActions croasdaleActions(const IsoInputs &in) {
  checkIsoInputs(in);
  const double a = radians(in.alphaDeg), th = radians(in.rubbleAngleDeg), ph = radians(in.rubbleFrictionDeg);
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a), tt = std::tan(th);
  const double w = in.D, h = in.h, hr = in.rubbleHeight, e = in.porosity, mu = in.mu, mi = in.muIce;
  CroasdaleActions r;
  r.xi = (sa + mu * ca) / (ca - mu * sa);
  r.Lc = std::pow(in.E * h * h * h / (12.0 * in.rhoW * in.g * (1.0 - in.nu * in.nu)), 0.25);
  r.crackLength = w + kPi * kPi * r.Lc / 4.0;
  // The weight of the ice on the face: its own (upward cone) or its buoyancy (downward cone:
  // the ice pushed under water, rho_i replaced by rho_w - rho_i).
  r.weightDensity = in.upward ? in.rhoI : in.rhoW - in.rhoI;
  const double rg = r.weightDensity * in.g;
  // Breaking: the 2-D beam-on-foundation load per width, over the width of the circumferential crack.
  r.HB = 0.68 * r.xi * in.sigmaF * std::pow(in.rhoW * in.g * std::pow(h, 5) / in.E, 0.25) * r.crackLength;
  const double q = 1.0 - tt / ta; // 1 - tan(theta) / tan(alpha)
  const double cotDiff = 1.0 / tt - 1.0 / ta;
  // Pushing the sheet through the rubble.
  r.HP = w * hr * hr * mi * rg * (1.0 - e) * q * q / (2.0 * tt);
  // Pushing the ride-up ice up the face through the rubble.
  const double P = 0.5 * mi * (mi + mu) * rg * (1.0 - e) * hr * hr * sa * cotDiff * q +
                   0.5 * (mi + mu) * rg * (1.0 - e) * hr * hr * ca / ta * q + hr * h * rg * (sa + mu * ca) / sa;
  r.HR = w * P / (ca - mu * sa);
  // Lifting the rubble on the sheet before it breaks.
  r.HL = (0.5 * hr * rg * (1.0 - e) * (cotDiff + std::tan(ph) * q) + in.cohesion) * r.xi * w * hr * q;
  // Turning the blocks at the top of the face.
  r.HT = 1.5 * w * h * h * rg * ca / (sa - mu * ca);
  r.denominator = 1.0 - r.HB / (in.sigmaF * r.crackLength * h);
  require(r.denominator > 0.0, "the breaking term H_B = " + num(r.HB) + " N reaches the sheet's in-plane capacity " +
                                   "sigma_f l_c h = " + num(in.sigmaF * r.crackLength * h) +
                                   " N: outside the range of Croasdale's method");
  r.FH = (r.HB + r.HP + r.HR + r.HL + r.HT) / r.denominator;
  // Every force passes the face as a normal force and its friction: V = H / xi (the 2-D analysis).
  r.FV = r.FH / r.xi;
  return r;
}

RalstonActions ralstonActions(const IsoInputs &in) {
  checkIsoInputs(in);
  const double a = radians(in.alphaDeg);
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a), mu = in.mu, y = in.yieldY;
  RalstonActions r;
  // Complete elliptic integrals of the first and second kind, modulus k = sin(alpha): the ice's
  // slip over the face integrated round the front half of the cone.
  r.K = std::comp_ellint_1(sa);
  r.Ek = std::comp_ellint_2(sa);
  r.G = in.rhoW * in.g * in.D * in.D / (4.0 * in.sigmaF * in.h);
  r.x = 1.0 + 1.0 / std::sqrt(3.0 * r.G + y / 2.0);
  r.A1 = (1.0 + y * r.x * std::log(r.x)) / (3.0 * (r.x - 1.0));
  r.A2 = (r.x - 1.0) * (r.x + 2.0) / 12.0;
  const double qd = 0.5 * kPi * sa * sa + 2.0 * mu * a * ca;
  r.f = sa + mu * r.K * ca;
  r.gFun = (sa + a / ca) / qd;
  r.hFun = (2.0 * sa * ca - 2.0 * mu * (r.Ek - ca * ca * r.K)) / qd;
  require(1.0 - mu * r.gFun > 0.0, "mu = " + num(mu) + " at alpha = " + num(in.alphaDeg) +
                                       " deg locks the ice on the cone (1 - mu g <= 0 in Ralston's A4)");
  r.A3 = (ta + mu * (r.Ek - r.f * r.gFun * ca)) / (4.0 * sa);
  r.A4 = ta / (1.0 - mu * r.gFun);
  r.B1 = r.hFun;
  r.B2 = (0.5 * kPi * ca - mu * a - r.hFun * r.f) / 4.0;
  // Ride-up weight: rho_w g on an upward cone (IEC 61400-3 takes rho_i; docs/model.md); the
  // buoyancy of the ice pushed down, (rho_w - rho_i) g, on a downward cone.
  r.weightDensity = in.upward ? in.rhoW : in.rhoW - in.rhoI;
  const double W = r.weightDensity * in.g * in.rideUpThickness * (in.D * in.D - in.DT * in.DT);
  r.FHBreaking = (r.A1 * in.sigmaF * in.h * in.h + r.A2 * in.rhoW * in.g * in.h * in.D * in.D) * r.A4;
  r.FHRideUp = r.A3 * W * r.A4;
  r.FH = r.FHBreaking + r.FHRideUp;
  r.FV = r.B1 * r.FH + r.B2 * W;
  return r;
}

double latticeFlexuralFactor(const std::string &packing, int layers, double lambda, double ksRatio) {
  // Bonds of radius R = lambda a / 2 between spheres a apart (kn_bar = 1: it cancels).
  const double R = 0.5 * lambda, A = kPi * R * R, I = 0.25 * kPi * R * R * R * R, J = 2.0 * I;
  const double kn = A, ks = ksRatio * A, kb = I, kt = ksRatio * J;
  const bool hex = packing == "hex";
  // In-plane modulus of a layer strained along x (square: its bonds along x; hexagonal: the
  // affine strain of its 0 / 60 / 120 deg bonds) and the rigidity of its bonds' own bending.
  const double c11 = hex ? (9.0 * kn + 3.0 * ks) / (4.0 * std::sqrt(3.0)) : kn;
  const double dBend = hex ? std::sqrt(3.0) * (3.0 * kb + kt) / 4.0 : kb;
  double D = 0.0;
  for (int l = 0; l < layers; ++l) {
    const double z = l - 0.5 * (layers - 1);
    D += c11 * z * z + dBend;
  }
  // The outer layer's bonds along x fail first: sigma_b = kn_bar a kappa (z_out + R).
  const double zOut = 0.5 * (layers - 1);
  const double mf = D / (zOut + R); // per sigma_b
  const double h = layers;
  return 6.0 * mf / (h * h);
}

double sheetFlexuralStrength(const CaseConfig &c, std::string *source) {
  if (!c.plate.present)
    throw ConfigError("iso: the case has no [plate]: give the ice's flexural strength (--flexural-strength)");
  if (c.plate.packing == "random")
    throw ConfigError("iso: the flexural strength of a random sheet has no formula in icedem (its bonds run in "
                      "every direction): give it with --flexural-strength");
  double sigmaB = c.bond.sigmaBMax;
  std::string how = "bond strength sigma_b_max " + num(c.bond.sigmaBMax) + " Pa";
  if (c.bond.salinity >= 0.0) {
    const double vb = brineVolumeFraction(c.bond.salinity, c.bond.temperature);
    sigmaB *= brineStrengthReduction(vb);
    how += " x exp(-4.29 sqrt(v_b)) at v_b = " + num(vb) + " = " + num(sigmaB) + " Pa";
  }
  const double factor = latticeFlexuralFactor(c.plate.packing, c.plate.layers, c.bond.radiusRatio, c.ice.ksRatio);
  const std::string lattice = std::string(c.plate.packing == "hex" ? "hexagonal" : "square (cubic)") +
                              " lattice factor " + num(factor) + " of " + std::to_string(c.plate.layers) +
                              " layer(s) of spheres (6 m_f / h^2, docs/model.md)";
  if (source)
    *source = how + ", times the " + lattice;
  return factor * sigmaB;
}

IsoCase isoCaseInputs(const CaseConfig &c, const IsoOverrides &o) {
  const StructureConfig &s = c.structure;
  if (!s.present)
    throw ConfigError("iso: the case " + c.path +
                      " has no [structure]; the ISO 19906 methods need an upward_cone or "
                      "downward_cone");
  if (s.shape != "upward_cone" && s.shape != "downward_cone")
    throw ConfigError("iso: structure.shape = \"" + s.shape +
                      "\"; the ISO 19906 cone methods need \"upward_cone\" or \"downward_cone\"");
  IsoCase r;
  IsoInputs &in = r.in;
  r.shape = s.shape;
  in.upward = s.shape == "upward_cone";
  in.alphaDeg = in.upward ? s.upwardAngle : s.downwardAngle;
  in.D = s.waterlineDiameter;
  in.h = c.ice.diameter * c.plate.layers;
  in.rhoI = c.ice.density;
  in.rhoW = c.water.density;
  in.g = std::fabs(c.run.gravity[2]);
  in.mu = c.contact.muWP;
  in.muIce = c.contact.muPP;
  in.nu = c.contact.poissonRatio;
  if (c.ice.youngsModulus > 0.0) {
    in.E = c.ice.youngsModulus;
    r.modulusSource = "ice.youngs_modulus";
  } else {
    in.E = 4.0 * c.ice.kn / (kPi * c.ice.diameter);
    r.modulusSource = "4 K_n / (pi D) from ice.kn";
  }
  if (std::isfinite(o.flexuralStrength)) {
    in.sigmaF = o.flexuralStrength;
    r.strengthSource = "given";
  } else {
    in.sigmaF = sheetFlexuralStrength(c, &r.strengthSource);
  }
  // The cone face runs from the waterline to the neck (column) diameter, or to the structure's
  // end where that comes first.
  const double a = radians(in.alphaDeg);
  if (!(in.alphaDeg > 0.0 && in.alphaDeg < 90.0))
    checkIsoInputs(in); // throws with the message for alpha
  const double toNeck = 0.5 * (in.D - s.columnDiameter) * std::tan(a);
  const double toEnd = in.upward ? s.top : -s.bottom;
  r.faceHeight = std::fmin(toNeck, toEnd);
  if (!(r.faceHeight > 0.0))
    throw ConfigError("iso: the cone face has no height above (below) the waterline (column diameter " +
                      num(s.columnDiameter) + " m, waterline diameter " + num(in.D) + " m)");
  in.DT = in.D - 2.0 * r.faceHeight / std::tan(a);
  if (std::isfinite(o.rubbleHeight)) {
    in.rubbleHeight = o.rubbleHeight;
    r.rubbleSource = "given";
  } else {
    in.rubbleHeight = r.faceHeight;
    r.rubbleSource = "the cone face's height from the waterline to the neck";
  }
  if (std::isfinite(o.rideUpThickness)) {
    in.rideUpThickness = o.rideUpThickness;
    r.rideUpSource = "given";
  } else {
    in.rideUpThickness = in.h;
    r.rideUpSource = "the ice thickness (one layer on the face)";
  }
  if (std::isfinite(o.porosity))
    in.porosity = o.porosity;
  if (std::isfinite(o.rubbleAngleDeg))
    in.rubbleAngleDeg = o.rubbleAngleDeg;
  if (std::isfinite(o.rubbleFrictionDeg))
    in.rubbleFrictionDeg = o.rubbleFrictionDeg;
  if (std::isfinite(o.cohesion))
    in.cohesion = o.cohesion;
  checkIsoInputs(in);
  return r;
}

void addIsoActions(JsonObject &out, const CaseConfig &c) {
  if (!c.structure.present || (c.structure.shape != "upward_cone" && c.structure.shape != "downward_cone"))
    return;
  try {
    const IsoCase ic = isoCaseInputs(c);
    const CroasdaleActions cr = croasdaleActions(ic.in);
    const RalstonActions ra = ralstonActions(ic.in);
    out.add("iso_flexural_strength_Pa", ic.in.sigmaF)
        .add("iso_croasdale_FH_N", cr.FH)
        .add("iso_croasdale_FV_N", cr.FV)
        .add("iso_ralston_FH_N", ra.FH)
        .add("iso_ralston_FV_N", ra.FV);
  } catch (const ConfigError &e) {
    out.add("iso_skipped", std::string(e.what()));
  }
}

} // namespace icedem
