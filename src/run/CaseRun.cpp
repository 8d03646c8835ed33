// What the cases of a batch share, and the memory a run needs.
#include "CaseRun.hpp"
#include "../geometry/Builders.hpp"
#include "../sim/Simulation.hpp"

#include <Kokkos_Core.hpp>

#include <sstream>

namespace icedem {

std::string physicsKey(const SimParams &p) {
  std::ostringstream s;
  s.precision(17);
  auto law = [&](const ContactLaw &c) {
    s << c.kn << ' ' << c.modulus << ' ' << c.poisson << ' ' << c.rigidWall << ' ' << c.ksRatio << ' ' << c.zeta << ' '
      << c.mu << ' ';
  };
  s << int(p.contactModel) << ' ';
  law(p.particleContact);
  law(p.wallContact);
  const BondLaw &b = p.bond;
  s << b.kn << ' ' << b.modulus << ' ' << b.ksRatio << ' ' << b.lambda << ' ' << b.sigmaB << ' ' << b.tauB << ' '
    << b.zeta << ' ' << b.elasticBreak << ' ' << b.absoluteNormal << ' ';
  s << p.gravity.x << ' ' << p.gravity.y << ' ' << p.gravity.z << ' ' << p.water << ' ';
  const WaterLaw &w = p.waterLaw;
  s << w.density << ' ' << w.level << ' ' << w.gravity << ' ' << w.drag << ' ' << w.current.x << ' ' << w.current.y
    << ' ' << w.current.z << ' ';
  s << p.driveVelocity.x << ' ' << p.driveVelocity.y << ' ' << p.driveVelocity.z << ' ' << p.skin << ' '
    << p.sortInterval;
  return s.str();
}

void checkMemory(const std::vector<std::unique_ptr<CaseRun>> &cases, const Comm &comm) {
  auto sig3 = [](double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  };
  auto gb = [&](double b) { return sig3(b / 1e9) + " GB"; };
  double n = 0.0;
  for (const auto &c : cases)
    n += estimatedParticles(c->config);
  if (!(n < 2.0e9))
    throw ConfigError("the run would hold about " + sig3(n) +
                      " particles; at most 2e9 (particle ids are 32-bit): a smaller sheet (plate.length, "
                      "plate.width) or larger particles (ice.diameter)");
  const double share = n / comm.size();
  // The device's memory is the host's on host backends (OpenMP, Serial): one budget for both.
  const bool separateDevice = kDeviceMemory;
  // The engine takes the first case's kernel items (a batch shares its run settings).
  const bool fused = resolveKernelItems(kernelItemsNamed(cases.front()->config.run.kernelItems)) == KernelItems::Fused;
  const double perParticle = fused ? kFusedDeviceBytesPerParticle : kDeviceBytesPerParticle;
  const double needDevice = share * (perParticle + (separateDevice ? 0.0 : kHostBytesPerParticle));
  const double needHost = share * kHostBytesPerParticle;
  const long long freeDevice = Simulation::deviceBytesFree(), freeHost = Simulation::hostBytesFree();
  if (freeDevice >= 0 && needDevice > double(freeDevice))
    throw ConfigError("the run needs about " + gb(needDevice) +
                      (separateDevice ? " of device memory (" : " of memory (") + std::to_string((long long)share) +
                      " particles x " + std::to_string(int(perParticle)) + " B) and " + gb(double(freeDevice)) +
                      " are free: a smaller sheet (plate.length, plate.width), larger particles (ice.diameter) "
                      "or more ranks");
  if (separateDevice && freeHost >= 0 && needHost > double(freeHost))
    throw ConfigError("the run needs about " + gb(needHost) + " of host memory to build its scene and " +
                      gb(double(freeHost)) + " are free");
}

} // namespace icedem
