// `icedem info`: the version, the backend and its configuration.
#include "../parallel/Comm.hpp"
#include "../run/Backend.hpp"
#include "KokkosSession.hpp"
#include "Commands.hpp"

#include <Kokkos_Core.hpp>

#include <iostream>
#include <sstream>

namespace icedem {

int infoMain(int threads, const char *argv0) {
  KokkosSession kokkos(threads, argv0);
  if (!Comm::world().root())
    return kExitOk; // under mpirun: one report
  std::cout << "icedem "
            << "0.1.0"
            << "\n"
            << "Kokkos version: " << KOKKOS_VERSION / 10000 << "." << (KOKKOS_VERSION / 100) % 100 << "."
            << KOKKOS_VERSION % 100 << "\n"
            << "default execution space: " << backendName() << "\n"
            << "concurrency: " << backendThreads() << "\n"
            << "incremental bond and contact state: " << kStatePrecision
            << (sizeof(StateReal) == 4 ? " (ICEDEM_STATE_FP32)" : "") << "\n"
            << "MPI: " << (MpiSession::enabled() ? "on" : "off (build with tools/build.sh --mpi)") << ", "
            << Comm::world().size() << (Comm::world().size() == 1 ? " rank" : " ranks") << "\n";
  std::ostringstream cfg;
  Kokkos::print_configuration(cfg, true);
  std::cout << cfg.str();
  return kExitOk;
}

} // namespace icedem
