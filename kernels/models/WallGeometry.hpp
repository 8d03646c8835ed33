#pragma once
/// \brief Rigid walls: planes, cylinders and surfaces of revolution (cones), with their contact
/// geometry against a sphere.
#include "../Types.hpp"

namespace icedem {

enum class WallType : int { Plane = 0, Cylinder = 1, Revolution = 2 };

/// \brief Most points of a surface-of-revolution profile.
constexpr int kMaxProfilePoints = 12;

/// \brief One rigid wall. Plane: `point`, unit `axis` = outward normal. Cylinder: `point` on
/// its axis, unit `axis`, `radius`; `halfLength` > 0 limits it along the axis. Revolution: a
/// solid of revolution about `axis` through `point`, its meridian the polyline (profileR[k],
/// profileZ[k]) with profileZ ascending (radius from the axis, height along it from `point`).
struct Wall {
  WallType type = WallType::Plane;
  Vec3 point, axis, velocity;
  double radius = 0.0;
  double halfLength = 0.0;
  int profilePoints = 0;
  double profileR[kMaxProfilePoints] = {};
  double profileZ[kMaxProfilePoints] = {};
  int idBegin = 0, idEnd = kAllIds; ///< the wall touches only particles with id in [idBegin, idEnd)
  /// Bounding cylinder of a surface of revolution (radius, axial range), for a quick rejection;
  /// boundRadius < 0: none. Set by setRevolutionBounds.
  double boundRadius = -1.0, boundLo = 0.0, boundHi = 0.0;
};

/// \brief Fills the bounding cylinder of a surface of revolution from its profile.
inline void setRevolutionBounds(Wall &w) {
  if (w.type != WallType::Revolution || w.profilePoints < 1)
    return;
  w.boundRadius = 0.0;
  w.boundLo = 1e300;
  w.boundHi = -1e300;
  for (int k = 0; k < w.profilePoints; ++k) {
    w.boundRadius = w.profileR[k] > w.boundRadius ? w.profileR[k] : w.boundRadius;
    w.boundLo = w.profileZ[k] < w.boundLo ? w.profileZ[k] : w.boundLo;
    w.boundHi = w.profileZ[k] > w.boundHi ? w.profileZ[k] : w.boundHi;
  }
}

/// \brief Closest-contact of a sphere with a wall: normal from the sphere to the wall,
/// overlap (> 0 when touching) and lever (centre to contact point).
struct WallContact {
  Vec3 normal;
  double overlap = -1.0;
  double lever = 0.0;
};

/// \brief Sphere centre at q (relative to the axis point) against a solid of revolution: the
/// nearest point of the meridian polyline in the (radial, axial) half-plane gives distance and
/// normal; a centre inside the solid (radius below the profile's at its height) is pushed out.
/// In a concave corner (the neck of a combined cone) the nearer segment makes the contact.
KOKKOS_INLINE_FUNCTION WallContact revolutionContact(const Wall &w, const Vec3 &q, double r) {
  WallContact c;
  const double h = dot(q, w.axis);
  Vec3 radial = q - h * w.axis;
  if (w.boundRadius >= 0.0) { // beyond the bounding cylinder by more than r: no contact
    const double reach = w.boundRadius + r;
    if (h < w.boundLo - r || h > w.boundHi + r || dot(radial, radial) > reach * reach)
      return c;
  }
  const double rho = norm(radial);
  Vec3 er;
  if (rho > 0.0) {
    er = (1.0 / rho) * radial;
  } else { // on the axis: any radial direction perpendicular to it
    er = fabsd(w.axis.x) < 0.9 ? cross(w.axis, Vec3{1, 0, 0}) : cross(w.axis, Vec3{0, 1, 0});
    er = (1.0 / norm(er)) * er;
  }
  double best = 1e300, cr = 0.0, cz = 0.0;
  for (int k = 0; k + 1 < w.profilePoints; ++k) {
    const double r0 = w.profileR[k], z0 = w.profileZ[k];
    const double dr = w.profileR[k + 1] - r0, dz = w.profileZ[k + 1] - z0;
    const double len2 = dr * dr + dz * dz;
    double s = len2 > 0.0 ? ((rho - r0) * dr + (h - z0) * dz) / len2 : 0.0;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    const double pr = r0 + s * dr, pz = z0 + s * dz;
    const double d2 = (rho - pr) * (rho - pr) + (h - pz) * (h - pz);
    if (d2 < best) {
      best = d2;
      cr = pr;
      cz = pz;
    }
  }
  const double dist = sqrtd(best);
  if (!(dist > 0.0) || dist > r + 1.0)
    return c;
  // Inside the solid: the profile's radius at this height exceeds the centre's.
  bool inside = false;
  for (int k = 0; k + 1 < w.profilePoints; ++k) {
    const double z0 = w.profileZ[k], z1 = w.profileZ[k + 1];
    if (h >= z0 && h <= z1 && z1 > z0) {
      const double R = w.profileR[k] + (h - z0) / (z1 - z0) * (w.profileR[k + 1] - w.profileR[k]);
      inside = rho < R;
      break;
    }
  }
  // Unit vector from the centre to the nearest surface point (reversed when inside).
  const Vec3 toSurface = (1.0 / dist) * ((cr - rho) * er + (cz - h) * w.axis);
  c.normal = inside ? -toSurface : toSurface;
  c.overlap = inside ? r + dist : r - dist;
  c.lever = inside ? 0.0 : dist;
  return c;
}

/// \brief Sphere (centre x, radius r) against wall w whose reference point has moved to `point`.
KOKKOS_INLINE_FUNCTION WallContact wallContact(const Wall &w, const Vec3 &point, const Vec3 &x, double r) {
  WallContact c;
  const Vec3 q = x - point;
  if (w.type == WallType::Plane) {
    const double s = dot(q, w.axis);
    if (s > -r) {
      c.normal = -w.axis;
      c.overlap = r - s;
      c.lever = s;
    }
    return c;
  }
  if (w.type == WallType::Revolution)
    return revolutionContact(w, q, r);
  const double h = dot(q, w.axis);
  if (w.halfLength > 0.0 && fabsd(h) > w.halfLength)
    return c;
  const Vec3 radial = q - h * w.axis;
  const double dist = norm(radial);
  if (dist <= 0.0)
    return c;
  c.normal = (-1.0 / dist) * radial;
  c.overlap = r + w.radius - dist;
  c.lever = dist - w.radius;
  return c;
}

/// \brief Whether a sphere (centre x, radius r) comes within `reach` of wall w at `point`: the
/// sphere grown by `reach` touches the wall grown by `reach` along a cylinder's axis. The signed
/// distance to a wall that only translates changes by at most the relative displacement, so a
/// sphere beyond reach stays clear of the wall while it and the wall together move less than
/// `reach`.
KOKKOS_INLINE_FUNCTION bool withinReach(const Wall &w, const Vec3 &point, const Vec3 &x, double r, double reach) {
  if (w.type == WallType::Cylinder && w.halfLength > 0.0) {
    const Vec3 q = x - point;
    const double h = dot(q, w.axis);
    if (fabsd(h) > w.halfLength + reach)
      return false;
    const Vec3 radial = q - h * w.axis;
    const double dist = norm(radial);
    return dist > 0.0 && r + reach + w.radius - dist > 0.0;
  }
  return wallContact(w, point, x, r + reach).overlap > 0.0;
}

} // namespace icedem
