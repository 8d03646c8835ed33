#pragma once
/// \brief Kokkos for the duration of a command, with the requested host thread count.
#include <Kokkos_Core.hpp>

#include <string>
#include <vector>

namespace icedem {

struct KokkosSession {
  std::vector<std::string> args;
  std::vector<char *> argv;
  KokkosSession(int threads, const char *argv0) {
    args.push_back(argv0);
    if (threads > 0)
      args.push_back("--kokkos-threads=" + std::to_string(threads));
    // Under mpirun, Kokkos gives each rank the GPU (local rank) mod (GPUs on the node).
    for (auto &a : args)
      argv.push_back(a.data());
    int argc = int(argv.size());
    Kokkos::initialize(argc, argv.data());
  }
  ~KokkosSession() { Kokkos::finalize(); }
  KokkosSession(const KokkosSession &) = delete;
  KokkosSession &operator=(const KokkosSession &) = delete;
};

} // namespace icedem
