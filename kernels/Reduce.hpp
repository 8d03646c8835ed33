#pragma once
/// \brief Join signature of array reductions across Kokkos 3.x (volatile) and 4.x.
#include <Kokkos_Core.hpp>

#if KOKKOS_VERSION < 40000
#define ICEDEM_JOIN_QUALIFIER volatile
#else
#define ICEDEM_JOIN_QUALIFIER
#endif
