#include "Builders.hpp"

#include "../physics/IceMaterial.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace icedem {

namespace {
Vec3 vec(const Array3 &a) { return {a[0], a[1], a[2]}; }
} // namespace

void bondNeighbours(Scene &scene, int first, double maxDistance) {
  const int end = int(scene.particles.size());
  const double inv = 1.0 / maxDistance;
  auto key = [&](long long ix, long long iy, long long iz) {
    return (ix * 73856093LL) ^ (iy * 19349663LL) ^ (iz * 83492791LL);
  };
  std::unordered_multimap<long long, int> hash;
  hash.reserve(size_t(end - first));
  auto cellOf = [&](const Vec3 &x, long long c[3]) {
    c[0] = (long long)std::floor(x.x * inv);
    c[1] = (long long)std::floor(x.y * inv);
    c[2] = (long long)std::floor(x.z * inv);
  };
  for (int i = first; i < end; ++i) {
    long long c[3];
    cellOf(scene.particles[i].x, c);
    hash.emplace(key(c[0], c[1], c[2]), i);
  }
  const double d2max = maxDistance * maxDistance;
  for (int i = first; i < end; ++i) {
    long long c[3];
    cellOf(scene.particles[i].x, c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto range = hash.equal_range(key(c[0] + dx, c[1] + dy, c[2] + dz));
          for (auto it = range.first; it != range.second; ++it) {
            const int j = it->second;
            if (j <= i)
              continue;
            const Vec3 d = scene.particles[j].x - scene.particles[i].x;
            if (dot(d, d) <= d2max)
              scene.bonds.push_back({i, j});
          }
        }
  }
  // Distinct cells can share a hash key: drop duplicates.
  std::sort(scene.bonds.begin(), scene.bonds.end(),
            [](const SceneBond &a, const SceneBond &b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  scene.bonds.erase(std::unique(scene.bonds.begin(), scene.bonds.end(),
                                [](const SceneBond &a, const SceneBond &b) { return a.i == b.i && a.j == b.j; }),
                    scene.bonds.end());
}

int addPlate(Scene &scene, const PlateConfig &plate, double D, double density) {
  const int first = int(scene.particles.size());
  const bool hex = plate.packing == "hex";
  const double rowSpacing = hex ? D * std::sqrt(3.0) / 2.0 : D;
  const int rows = int(std::floor(plate.width / rowSpacing + 1e-9)) + 1;
  const int cols = int(std::floor(plate.length / D + 1e-9)) + 1;
  const Vec3 o = vec(plate.origin);
  auto has = [&](const char *edge) {
    return std::find(plate.fixedEdges.begin(), plate.fixedEdges.end(), edge) != plate.fixedEdges.end();
  };
  const bool xm = has("x-"), xp = has("x+"), ym = has("y-"), yp = has("y+");
  for (int l = 0; l < plate.layers; ++l)
    for (int r = 0; r < rows; ++r) {
      const double shift = (hex && (r % 2 == 1)) ? 0.5 * D : 0.0;
      const int nc = (shift > 0.0 && shift + (cols - 1) * D > plate.length + 1e-9 * D) ? cols - 1 : cols;
      for (int c = 0; c < nc; ++c) {
        SceneParticle p;
        p.x = o + Vec3{shift + c * D, r * rowSpacing, l * D};
        p.radius = 0.5 * D;
        p.density = density;
        const bool edge = (xm && c == 0) || (xp && c == nc - 1) || (ym && r == 0) || (yp && r == rows - 1);
        p.flag = edge ? kFixed : kFree;
        scene.particles.push_back(p);
      }
    }
  bondNeighbours(scene, first, D * (1.0 + 1e-6));
  return first;
}

Scene buildScene(const CaseConfig &config) {
  Scene scene;
  if (config.plate.present)
    addPlate(scene, config.plate, config.ice.diameter, config.ice.density);
  for (const auto &s : config.spheres) {
    SceneParticle p;
    p.x = vec(s.position);
    p.v = vec(s.velocity);
    p.radius = s.radius;
    p.density = s.density;
    scene.particles.push_back(p);
  }
  for (const auto &wc : config.walls) {
    Wall w;
    w.type = wc.type == "cylinder" ? WallType::Cylinder : WallType::Plane;
    w.point = vec(wc.point);
    w.axis = vec(wc.axis);
    w.velocity = vec(wc.velocity);
    w.radius = wc.radius;
    w.halfLength = wc.halfLength;
    scene.walls.push_back(w);
    scene.wallNames.push_back(wc.name);
  }
  return scene;
}

SimParams buildParams(const CaseConfig &c, const Scene &scene, TimeStepBound *boundOut) {
  SimParams p;
  const IceConfig &ice = c.ice;
  for (ContactLaw *law : {&p.particleContact, &p.wallContact}) {
    law->kn = ice.kn;
    law->modulus = ice.youngsModulus;
    law->ksRatio = ice.ksRatio;
  }
  p.particleContact.mu = c.contact.muPP;
  p.particleContact.zeta = dampingRatioFromRestitution(c.contact.ePP);
  p.wallContact.mu = c.contact.muWP;
  p.wallContact.zeta = dampingRatioFromRestitution(c.contact.eWP);

  p.bond.kn = ice.kn;
  p.bond.modulus = ice.youngsModulus;
  p.bond.ksRatio = ice.ksRatio;
  p.bond.lambda = c.bond.radiusRatio;
  double beta = 1.0;
  if (c.bond.salinity >= 0)
    beta = brineStrengthReduction(brineVolumeFraction(c.bond.salinity, c.bond.temperature));
  p.bond.sigmaB = beta * c.bond.sigmaBMax;
  p.bond.tauB = c.bond.tauRatio * p.bond.sigmaB;
  p.bond.zeta = c.bond.dampingRatio < 0 ? p.particleContact.zeta : c.bond.dampingRatio;

  p.gravity = vec(c.run.gravity);
  double dMax = 0.0;
  for (const auto &q : scene.particles)
    dMax = std::max(dMax, 2.0 * q.radius);
  p.skin = c.run.skinRatio * dMax;
  p.sortInterval = c.run.sortInterval;

  const TimeStepBound b = stableTimeStep(p, scene);
  if (boundOut)
    *boundOut = b;
  if (c.run.dt > 0.0) {
    if (c.run.dt > b.bound) {
      std::ostringstream s;
      s << c.path << ": run.dt = " << c.run.dt << " s exceeds the stable bound " << b.bound << " s (stiffest spring "
        << b.stiffness << " N/m on the lightest particle " << b.mass << " kg); allowed: 0 < dt <= " << b.bound
        << ", or dt = 0 for dt_safety x bound";
      throw ConfigError(s.str());
    }
    p.dt = c.run.dt;
  } else {
    p.dt = c.run.dtSafety * b.bound;
  }
  return p;
}

} // namespace icedem
