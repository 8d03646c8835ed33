#pragma once
/// \brief Rigid walls: planes and cylinders, moving at constant velocity.
#include "../Types.hpp"

namespace icedem {

enum class WallType : int { Plane = 0, Cylinder = 1 };

/// \brief One rigid wall. Plane: `point`, unit `axis` = outward normal. Cylinder: `point` on
/// its axis, unit `axis`, `radius`; `halfLength` > 0 limits it along the axis.
struct Wall {
  WallType type = WallType::Plane;
  Vec3 point, axis, velocity;
  double radius = 0.0;
  double halfLength = 0.0;
};

/// \brief Closest-contact of a sphere with a wall: normal from the sphere to the wall,
/// overlap (> 0 when touching) and lever (centre to contact point).
struct WallContact {
  Vec3 normal;
  double overlap = -1.0;
  double lever = 0.0;
};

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

} // namespace icedem
