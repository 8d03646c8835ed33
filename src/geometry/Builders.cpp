#include "Builders.hpp"

#include "../physics/IceMaterial.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <limits>
#include <stdexcept>

namespace icedem {

namespace {

/// Particle indices binned in cubic cells of size `cell` (host-side builders only): insert every
/// point, build(), then query the 27 cells around a point (queries may run in parallel). A
/// counting sort into a dense grid over the points' bounding box. Within a cell the
/// indices come in reverse order of insertion, cells in z, y, x order: the order in which the
/// earlier multimap hash visited them, so every builder gives its packing bit for bit as before.
class SpatialHash {
public:
  SpatialHash(double cell) : inv_(1.0 / cell) {}
  /// Empties the hash, keeping its memory for the next fill.
  void clear() {
    points_.clear();
    built_ = false;
  }
  void insert(const Vec3 &x, int i) {
    points_.push_back({x, i});
    built_ = false;
  }
  template <class F> void forNeighbours(const Vec3 &x, F &&f) const {
    if (!built_)
      throw std::logic_error("SpatialHash queried before build()");
    if (points_.empty())
      return;
    const long long c[3] = {cellOf(x.x), cellOf(x.y), cellOf(x.z)};
    for (int dz = -1; dz <= 1; ++dz) {
      const long long iz = c[2] + dz - lo_[2];
      if (iz < 0 || iz >= n_[2])
        continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const long long iy = c[1] + dy - lo_[1];
        if (iy < 0 || iy >= n_[1])
          continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const long long ix = c[0] + dx - lo_[0];
          if (ix < 0 || ix >= n_[0])
            continue;
          const size_t cell = size_t((iz * n_[1] + iy) * n_[0] + ix);
          for (size_t k = start_[cell]; k < start_[cell + 1]; ++k)
            f(index_[k]);
        }
      }
    }
  }

  void build() {
    built_ = true;
    if (points_.empty())
      return;
    long long hi[3];
    for (int k = 0; k < 3; ++k) {
      lo_[k] = std::numeric_limits<long long>::max();
      hi[k] = std::numeric_limits<long long>::min();
    }
    cells_.resize(points_.size());
    for (const Point &p : points_) {
      const long long c[3] = {cellOf(p.x.x), cellOf(p.x.y), cellOf(p.x.z)};
      for (int k = 0; k < 3; ++k) {
        lo_[k] = std::min(lo_[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    }
    for (int k = 0; k < 3; ++k)
      n_[k] = hi[k] - lo_[k] + 1;
    if (double(n_[0]) * double(n_[1]) * double(n_[2]) > 1e9)
      throw std::runtime_error(
          "builder cell grid of more than 1e9 cells: the points spread too far for their cell size");
    start_.assign(size_t(n_[0] * n_[1] * n_[2]) + 1, 0);
    for (size_t k = 0; k < points_.size(); ++k) {
      const Point &p = points_[k];
      cells_[k] = ((cellOf(p.x.z) - lo_[2]) * n_[1] + (cellOf(p.x.y) - lo_[1])) * n_[0] + (cellOf(p.x.x) - lo_[0]);
      ++start_[size_t(cells_[k]) + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c)
      start_[c] += start_[c - 1];
    index_.resize(points_.size());
    fill_.assign(start_.begin(), start_.end() - 1);
    for (size_t k = points_.size(); k-- > 0;) // the last inserted first within each cell
      index_[fill_[size_t(cells_[k])]++] = points_[k].i;
  }

private:
  struct Point {
    Vec3 x;
    int i;
  };
  long long cellOf(double v) const { return (long long)std::floor(v * inv_); }
  double inv_;
  std::vector<Point> points_;
  bool built_ = false;
  long long lo_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};
  std::vector<size_t> start_, fill_;
  std::vector<int> index_;
  std::vector<long long> cells_;
};

/// Bonds the pairs i < j of [first, end) for which `close(i, j)` holds, among hash neighbours.
template <class Close> void bondPairs(Scene &scene, int first, double cell, Close &&close) {
  const int end = int(scene.particles.size());
  SpatialHash hash(cell);
  for (int i = first; i < end; ++i)
    hash.insert(scene.particles[i].x, i);
  hash.build();
  for (int i = first; i < end; ++i)
    hash.forNeighbours(scene.particles[i].x, [&](int j) {
      if (j > i && close(i, j))
        scene.bonds.push_back({i, j});
    });
}

} // namespace

void bondNeighbours(Scene &scene, int first, double maxDistance) {
  const double d2max = maxDistance * maxDistance;
  bondPairs(scene, first, maxDistance, [&](int i, int j) {
    const Vec3 d = scene.particles[j].x - scene.particles[i].x;
    return dot(d, d) <= d2max;
  });
}

void bondByGap(Scene &scene, int first, double maxGap) {
  double rMax = 0.0;
  for (size_t i = first; i < scene.particles.size(); ++i)
    rMax = std::max(rMax, scene.particles[i].radius);
  bondPairs(scene, first, 2.0 * rMax + maxGap, [&](int i, int j) {
    const auto &a = scene.particles[i], &b = scene.particles[j];
    return norm(b.x - a.x) - a.radius - b.radius <= maxGap;
  });
}

namespace {

/// Dense random packing of spheres in the box [0, size]: random centres, radii grown from 70% to
/// full size while overlaps with neighbours and the box faces are relaxed (each overlapping pair
/// pushed apart by half its overlap per sweep), then relaxed until the largest overlap is below
/// 0.2% of the mean diameter; the radii of pairs still overlapping then shrink to touching. `planar`: every centre in
/// the plane z = 0 and the box only in x and y, `targetFraction` then the fraction of the area the spheres' equators
/// cover.
std::vector<SceneParticle> randomPacking(const Vec3 &size, double D, double poly, double targetFraction, unsigned seed,
                                         double density, bool planar = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // With U uniform in (-1, 1): E[(1 + pU)^3] = 1 + p^2 (volume), E[(1 + pU)^2] = 1 + p^2 / 3 (area).
  const double meanVolume = M_PI / 6.0 * D * D * D * (1.0 + poly * poly);
  const double meanArea = M_PI / 4.0 * D * D * (1.0 + poly * poly / 3.0);
  const int n = int(std::round(planar ? targetFraction * size.x * size.y / meanArea
                                      : targetFraction * size.x * size.y * size.z / meanVolume));
  std::vector<SceneParticle> ps(n);
  std::vector<double> radius(n);
  for (int i = 0; i < n; ++i) {
    radius[i] = 0.5 * D * (1.0 + poly * (2.0 * u(rng) - 1.0));
    const double x = u(rng) * size.x, y = u(rng) * size.y, z = u(rng) * size.z;
    ps[i].x = {x, y, planar ? 0.0 : z};
    ps[i].density = density;
  }
  const double tolerance = 2e-3 * D;
  const int growSweeps = 400, maxSweeps = 6000;
  std::vector<Vec3> push(n);
  std::vector<double> worstOf(n);
  SpatialHash hash(1.2 * D * (1.0 + poly));
  for (int sweep = 0; sweep < maxSweeps; ++sweep) {
    const double scale = sweep < growSweeps ? 0.7 + 0.3 * double(sweep) / growSweeps : 1.0;
    hash.clear();
    for (int i = 0; i < n; ++i)
      hash.insert(ps[i].x, i);
    hash.build();
    // Each particle's push depends only on the positions before the sweep, so the particles are
    // independent (and the result is the same on any number of threads).
    Kokkos::parallel_for(
        "icedem::random_packing_sweep", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>(0, n), [&](int i) {
          Vec3 pi{};
          double worst = 0.0;
          const double ri = scale * radius[i];
          hash.forNeighbours(ps[i].x, [&](int j) {
            if (j == i)
              return;
            const Vec3 d = ps[i].x - ps[j].x;
            const double reach = ri + scale * radius[j], d2 = dot(d, d);
            if (d2 > reach * reach * (1.0 + 1e-12)) // clearly apart: spare the square root
              return;
            const double dist = std::sqrt(d2), overlap = reach - dist;
            if (overlap <= 0.0 || dist <= 0.0)
              return;
            worst = std::max(worst, overlap);
            pi += (0.5 * overlap / dist) * d;
          });
          // Box faces: the sphere stays inside.
          const double lo[3] = {ps[i].x.x - ri, ps[i].x.y - ri, ps[i].x.z - ri};
          const double hi[3] = {ps[i].x.x + ri - size.x, ps[i].x.y + ri - size.y, ps[i].x.z + ri - size.z};
          double *pc[3] = {&pi.x, &pi.y, &pi.z};
          for (int k = 0; k < (planar ? 2 : 3); ++k) {
            if (lo[k] < 0.0) {
              *pc[k] -= lo[k];
              worst = std::max(worst, -lo[k]);
            }
            if (hi[k] > 0.0) {
              *pc[k] -= hi[k];
              worst = std::max(worst, hi[k]);
            }
          }
          push[i] = pi;
          worstOf[i] = worst;
        });
    const double worst = *std::max_element(worstOf.begin(), worstOf.end());
    if (sweep >= growSweeps && worst < tolerance)
      break; // within tolerance as it stands (a further push could overshoot it)
    for (int i = 0; i < n; ++i)
      ps[i].x += push[i];
  }
  // The overlaps left (below the tolerance) would turn into contact forces K_n x overlap once a
  // bond between the pair breaks, far above a bond's strength for stiff ice (Bohai: 1.6e9 N/m x
  // 0.4 mm = 640 kN against 7.2 kN), and set off a cascade of failures. So every pair still
  // overlapping loses half its overlap from each radius; radii only shrink, so no pair fixed
  // earlier overlaps again, and the packing ends free of overlaps (radii change by less than
  // the tolerance).
  hash.clear();
  for (int i = 0; i < n; ++i)
    hash.insert(ps[i].x, i);
  hash.build();
  for (int i = 0; i < n; ++i)
    hash.forNeighbours(ps[i].x, [&](int j) {
      if (j <= i)
        return;
      const double overlap = radius[i] + radius[j] - norm(ps[i].x - ps[j].x);
      if (overlap > 0.0) {
        const double cut = 0.5 * overlap * (1.0 + 1e-9) + 1e-15 * D;
        radius[i] -= cut;
        radius[j] -= cut;
      }
    });
  for (int i = 0; i < n; ++i)
    ps[i].radius = radius[i];
  return ps;
}

} // namespace

Vec3 addBeam(Scene &scene, const BeamConfig &beam, double D, double density) {
  const int first = int(scene.particles.size());
  if (beam.packing == "cubic") {
    const int nx = std::max(1, int(std::lround(beam.length / D)));
    const int ny = std::max(1, int(std::lround(beam.width / D)));
    const int nz = std::max(1, int(std::lround(beam.height / D)));
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          SceneParticle p;
          p.x = {(i + 0.5) * D, (j + 0.5) * D, (k + 0.5) * D};
          p.radius = 0.5 * D;
          p.density = density;
          scene.particles.push_back(p);
        }
    bondNeighbours(scene, first, D * (1.0 + 1e-6));
    return {nx * D, ny * D, nz * D};
  }
  const Vec3 size{beam.length, beam.width, beam.height};
  for (const auto &p : randomPacking(size, D, beam.polydispersity, 0.6, unsigned(beam.seed), density))
    scene.particles.push_back(p);
  bondByGap(scene, first, beam.bondGapRatio * D);
  return size;
}

void addBendingRollers(Scene &scene, const BendingConfig &bending, const Vec3 &beam) {
  const double R = bending.rollerRadius, xc = 0.5 * beam.x, yc = 0.5 * beam.y;
  // Each roller just touches the beam: the highest support position (lowest loader position)
  // that overlaps no particle, whether the roller sits on a column or between two.
  auto touching = [&](double x, bool below) {
    double z = below ? 1e300 : -1e300;
    for (const auto &p : scene.particles) {
      const double reach = p.radius + R, dx = p.x.x - x;
      if (std::fabs(dx) >= reach)
        continue;
      const double dz = std::sqrt(reach * reach - dx * dx);
      z = below ? std::min(z, p.x.z - dz) : std::max(z, p.x.z + dz);
    }
    return z;
  };
  auto roller = [&](const char *name, double x, double z, double vz, WallRole role) {
    Wall w;
    w.type = WallType::Cylinder;
    w.point = {x, yc, z};
    w.axis = {0, 1, 0};
    w.radius = R;
    w.velocity = {0, 0, vz};
    scene.addWall(w, name, role);
  };
  roller("support_left", xc - 0.5 * bending.span, touching(xc - 0.5 * bending.span, true), 0.0, WallRole::Boundary);
  roller("support_right", xc + 0.5 * bending.span, touching(xc + 0.5 * bending.span, true), 0.0, WallRole::Boundary);
  roller("loader", xc, touching(xc, false), -bending.speed, WallRole::Loader);
}

int addPlate(Scene &scene, const PlateConfig &plate, double D, double density) {
  const int first = int(scene.particles.size());
  const bool hex = plate.packing == "hex";
  const double rowSpacing = hex ? D * std::sqrt(3.0) / 2.0 : D;
  const int rows = int(std::floor(plate.width / rowSpacing + 1e-9)) + 1;
  const int cols = int(std::floor(plate.length / D + 1e-9)) + 1;
  const Vec3 o = toVec3(plate.origin);
  auto has = [&](const char *edge) {
    return std::find(plate.fixedEdges.begin(), plate.fixedEdges.end(), edge) != plate.fixedEdges.end();
  };
  const bool xm = has("x-"), xp = has("x+"), ym = has("y-"), yp = has("y+");
  auto driven = [&](const char *edge) {
    return std::find(plate.drivenEdges.begin(), plate.drivenEdges.end(), edge) != plate.drivenEdges.end();
  };
  const bool dxm = driven("x-"), dxp = driven("x+"), dym = driven("y-"), dyp = driven("y+");
  // Adds a particle with the flag of the edges it lies on. A sheet with driven edges is dragged as
  // a whole: it starts drifting at the boundary velocity (no start-up shock from its edges).
  auto place = [&](SceneParticle p, bool onXm, bool onXp, bool onYm, bool onYp) {
    const bool edge = (xm && onXm) || (xp && onXp) || (ym && onYm) || (yp && onYp);
    const bool drive = (dxm && onXm) || (dxp && onXp) || (dym && onYm) || (dyp && onYp);
    p.flag = edge ? kFixed : (drive ? kDriven : kFree);
    if (!plate.drivenEdges.empty() && !edge)
      p.v = toVec3(plate.driveVelocity);
    scene.particles.push_back(p);
  };
  if (plate.packing == "random") {
    // One layer over the extent of the lattices' sheet (centres over [0, L] x [0, W], so its edges
    // half a diameter beyond); an edge holds the particles whose rims lie within D/2 of its side.
    const double edgeBand = 0.5 * D;
    const Vec3 box{plate.length + D, plate.width + D, D};
    for (auto p :
         randomPacking(box, D, plate.polydispersity, kPlateRandomAreaFraction, unsigned(plate.seed), density, true)) {
      const double x = p.x.x - p.radius, y = p.x.y - p.radius;                   // rim distances from x- and y-
      const double xr = box.x - p.x.x - p.radius, yr = box.y - p.x.y - p.radius; // from x+ and y+
      p.x = o + Vec3{p.x.x - 0.5 * D, p.x.y - 0.5 * D, 0.0};
      place(p, x < edgeBand, xr < edgeBand, y < edgeBand, yr < edgeBand);
    }
    bondByGap(scene, first, plate.bondGapRatio * D);
    return first;
  }
  for (int l = 0; l < plate.layers; ++l)
    for (int r = 0; r < rows; ++r) {
      const double shift = (hex && (r % 2 == 1)) ? 0.5 * D : 0.0;
      const int nc = (shift > 0.0 && shift + (cols - 1) * D > plate.length + 1e-9 * D) ? cols - 1 : cols;
      for (int c = 0; c < nc; ++c) {
        SceneParticle p;
        p.x = o + Vec3{shift + c * D, r * rowSpacing, l * D};
        p.radius = 0.5 * D;
        p.density = density;
        place(p, c == 0, c == nc - 1, r == 0, r == rows - 1);
      }
    }
  bondNeighbours(scene, first, D * (1.0 + 1e-6));
  return first;
}

std::vector<std::pair<double, double>> structureProfile(const StructureConfig &s) {
  std::vector<std::pair<double, double>> p;
  const double Rw = 0.5 * s.waterlineDiameter, Rc = 0.5 * s.columnDiameter;
  const double tu = std::tan(s.upwardAngle * M_PI / 180.0), td = std::tan(s.downwardAngle * M_PI / 180.0);
  const double zb = s.bottom, zt = s.top;
  if (s.shape == "profile") {
    for (size_t k = 0; k < s.profileR.size(); ++k)
      p.push_back({s.profileR[k], s.profileZ[k]});
    return p;
  }
  p.push_back({0.0, zb});
  if (s.shape == "cylinder") {
    p.push_back({Rw, zb});
    p.push_back({Rw, zt});
  } else if (s.shape == "upward_cone") {
    // r(z) = Rw - z / tan(theta_u) from the bottom up to the neck where it meets the column.
    const double zNeck = std::min(zt, (Rw - Rc) * tu);
    p.push_back({Rw - zb / tu, zb});
    p.push_back({Rw - zNeck / tu, zNeck});
    if (zNeck < zt)
      p.push_back({Rc, zt});
  } else if (s.shape == "downward_cone") {
    // r(z) = Rw + z / tan(theta_d) from the neck below up to the top.
    const double zNeck = std::max(zb, -(Rw - Rc) * td);
    if (zNeck > zb)
      p.push_back({Rc, zb});
    p.push_back({Rw + zNeck / td, zNeck});
    p.push_back({Rw + zt / td, zt});
  } else { // combined cone: downward cone below the junction, upward cone above it
    const double zj = s.junction;
    // The waterline lies on one of the two cones; the widest radius follows from it.
    const double Rj = zj <= 0.0 ? Rw + (0.0 - zj) / tu : Rw + zj / td;
    const double zLow = std::max(zb, zj - (Rj - Rc) * td), zHigh = std::min(zt, zj + (Rj - Rc) * tu);
    if (zLow > zb)
      p.push_back({Rc, zb});
    p.push_back({Rj - (zj - zLow) / td, zLow});
    p.push_back({Rj, zj});
    p.push_back({Rj - (zHigh - zj) / tu, zHigh});
    if (zHigh < zt)
      p.push_back({Rc, zt});
  }
  p.push_back({0.0, zt});
  return p;
}

double floatingDepth(const std::vector<std::pair<double, double>> &spheres, double ratio) {
  double volume = 0.0, rMax = 0.0, top = 0.0;
  for (const auto &[r, h] : spheres) {
    volume += 4.0 / 3.0 * M_PI * r * r * r;
    rMax = std::max(rMax, r);
    top = std::max(top, h);
  }
  auto submerged = [&](double depth) { // depth of the lowest centres below the level
    double v = 0.0;
    for (const auto &[r, h] : spheres)
      v += submergedVolume(r, h - depth);
    return v;
  };
  double lo = -rMax, hi = top + rMax;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (submerged(mid) < ratio * volume ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double floatingCentreDepth(double r, int layers, double D, double ratio) {
  std::vector<std::pair<double, double>> spheres;
  for (int l = 0; l < layers; ++l)
    spheres.push_back({r, l * D});
  return floatingDepth(spheres, ratio);
}

double estimatedParticles(const CaseConfig &c) {
  const double D = c.ice.diameter;
  double n = double(c.spheres.size());
  if (c.plate.present) {
    const double rowSpacing = c.plate.packing == "hex" ? D * std::sqrt(3.0) / 2.0 : D;
    const double perArea = c.plate.packing == "random" ? 1.0 / (M_PI * 0.25 * 0.81 * D * D) : 1.0;
    n += c.plate.packing == "random"
             ? perArea * (c.plate.length + D) * (c.plate.width + D)
             : (std::floor(c.plate.length / D) + 1.0) * (std::floor(c.plate.width / rowSpacing) + 1.0) * c.plate.layers;
  }
  if (c.beam.present)
    n += (c.beam.length / D + 1.0) * (c.beam.width / D + 1.0) * (c.beam.height / D + 1.0) *
         (c.beam.packing == "random" ? 2.0 : 1.0);
  return n;
}

Scene buildScene(const CaseConfig &config) {
  Scene scene;
  if (config.plate.present) {
    PlateConfig plate = config.plate;
    if (plate.floating)
      plate.origin[2] = 0.0; // lowered to its draft below
    const int first = addPlate(scene, plate, config.ice.diameter, config.ice.density);
    if (plate.floating) { // the sheet starts at rest at its equilibrium draft
      // The spheres that float it: each particle of a random plate; of a lattice one sphere per
      // layer, since all of a layer's are alike.
      std::vector<std::pair<double, double>> spheres;
      if (plate.packing == "random")
        for (size_t i = first; i < scene.particles.size(); ++i)
          spheres.push_back({scene.particles[i].radius, 0.0});
      else
        for (int l = 0; l < plate.layers; ++l)
          spheres.push_back({0.5 * config.ice.diameter, l * config.ice.diameter});
      const double z = config.water.level - floatingDepth(spheres, config.ice.density / config.water.density);
      for (size_t i = first; i < scene.particles.size(); ++i)
        scene.particles[i].x.z += z;
    }
  }
  if (config.beam.present) {
    scene.beamExtents = addBeam(scene, config.beam, config.ice.diameter, config.ice.density);
    if (config.bending.present)
      addBendingRollers(scene, config.bending, scene.beamExtents);
  }
  for (const auto &s : config.spheres) {
    SceneParticle p;
    p.x = toVec3(s.position);
    p.v = toVec3(s.velocity);
    p.radius = s.radius;
    p.density = s.density;
    scene.particles.push_back(p);
  }
  if (config.structure.present) {
    const auto profile = structureProfile(config.structure);
    if (profile.size() > size_t(kMaxProfilePoints))
      throw ConfigError(config.path + ": structure profile has more than " + std::to_string(kMaxProfilePoints) +
                        " points");
    Wall w;
    w.type = WallType::Revolution;
    w.axis = {0, 0, 1};
    w.velocity = {0, 0, 0}; // its motion comes from the structure model
    w.profilePoints = int(profile.size());
    double widest = 0.0;
    for (size_t k = 0; k < profile.size(); ++k) {
      w.profileR[k] = profile[k].first;
      w.profileZ[k] = profile[k].second;
      widest = std::max(widest, 2.0 * profile[k].first);
    }
    // One wall a leg (a jacket's legs at their offsets); no two legs may touch.
    const StructureConfig &sc = config.structure;
    const std::vector<std::string> names = structureLegNames(sc);
    for (size_t a = 0; a < sc.legX.size(); ++a)
      for (size_t b = a + 1; b < sc.legX.size(); ++b) {
        const double d = std::hypot(sc.legX[a] - sc.legX[b], sc.legY[a] - sc.legY[b]);
        if (!(d >= widest))
          throw ConfigError(config.path + ": legs " + std::to_string(a + 1) + " and " + std::to_string(b + 1) +
                            " are " + std::to_string(d) +
                            " m apart; allowed: at least the structure's widest diameter, " + std::to_string(widest) +
                            " m");
      }
    for (size_t k = 0; k < names.size(); ++k) {
      w.point = toVec3(sc.position);
      if (!sc.legX.empty())
        w.point += Vec3{sc.legX[k], sc.legY[k], 0.0};
      scene.addWall(w, names[k], WallRole::Structure);
    }
  }
  for (const auto &wc : config.walls) {
    Wall w;
    w.type = wc.type == "cylinder" ? WallType::Cylinder : WallType::Plane;
    w.point = toVec3(wc.point);
    w.axis = toVec3(wc.axis);
    w.velocity = toVec3(wc.velocity);
    w.radius = wc.radius;
    w.halfLength = wc.halfLength;
    scene.addWall(w, wc.name);
  }
  // No wall may start inside the ice: the stiff contact would fire it apart in the first step.
  for (size_t k = 0; k < scene.walls.size(); ++k)
    for (const auto &p : scene.particles) {
      const WallContact c = wallContact(scene.walls[k], scene.walls[k].point, p.x, p.radius);
      if (c.overlap > 1e-6 * p.radius) {
        std::ostringstream msg;
        msg << config.path << ": wall '" << scene.wallNames[k] << "' overlaps the particle at (" << p.x.x << ", "
            << p.x.y << ", " << p.x.z << ") by " << c.overlap << " m at t = 0; move it clear of the ice";
        throw ConfigError(msg.str());
      }
    }
  return scene;
}

} // namespace icedem
