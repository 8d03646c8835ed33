#!/usr/bin/env bash
# icedem set-up: installs the Debian packages the build needs and builds Kokkos 3.4.01 from the
# Debian `trilinos` source package with the project's patches, into a cache folder.
#
#   tools/setup.sh            packages + Kokkos (OpenMP + Serial)
#   tools/setup.sh --cuda     also Kokkos (CUDA + Serial, sm_90), then builds the project with
#                             nvcc into build-cuda/ (tools/build.sh --cuda)
#   tools/setup.sh --mpi      also Open MPI (the MPI domain decomposition: tools/build.sh --mpi)
#
# Idempotent: every stage leaves a stamp and is skipped when it is there. The cache folder is
# $ICEDEM_CACHE (default: <repo>/.cache). A Kokkos already named by Kokkos_ROOT is used instead.
set -euo pipefail
shopt -s nullglob

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${ICEDEM_CACHE:-$repo/.cache}
want_cuda=0
want_mpi=0
project_build=1
for arg in "$@"; do
  case $arg in
  --cuda) want_cuda=1 ;;
  --mpi) want_mpi=1 ;;
  --no-project-build) project_build=0 ;;
  -h | --help)
    sed -n 2,12p "${BASH_SOURCE[0]}"
    exit 0
    ;;
  *)
    echo "setup.sh: unknown option '$arg' (allowed: --cuda, --mpi, --no-project-build)" >&2
    exit 2
    ;;
  esac
done
mkdir -p "$cache"
log() { echo "[setup] $*"; }

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

# ---------------------------------------------------------------- Debian packages
packages=(cmake g++ make pkg-config dpkg-dev libeigen3-dev libhdf5-dev hdf5-tools libgtest-dev
  libtomlplusplus-dev libcli11-dev clang-format xz-utils
  python3-numpy python3-matplotlib python3-h5py)
if [ $want_mpi -eq 1 ]; then packages+=(libopenmpi-dev openmpi-bin); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  log "Debian packages present"
fi

if [ -n "${Kokkos_ROOT:-}" ]; then
  log "Kokkos_ROOT=$Kokkos_ROOT given: not building Kokkos"
  if [ $want_cuda -eq 1 ] && [ $project_build -eq 1 ]; then exec "$repo/tools/build.sh" --cuda; fi
  exit 0
fi

# ---------------------------------------------------------------- Kokkos source
kokkos_src=$cache/kokkos-3.4.01-src
if [ ! -f "$kokkos_src/.patched" ]; then
  tarballs=("$cache"/trilinos_13.2.0*.orig.tar.*)
  if [ ${#tarballs[@]} -eq 0 ]; then
    log "downloading the Debian trilinos source package (Kokkos 3.4.01 inside)"
    "$repo/tools/debian_source.sh" trilinos "$cache"
    tarballs=("$cache"/trilinos_13.2.0*.orig.tar.*)
    [ ${#tarballs[@]} -gt 0 ] || { echo "setup.sh: trilinos source download failed" >&2; exit 1; }
  fi
  tarball=${tarballs[0]}
  log "extracting Kokkos from $(basename "$tarball")"
  rm -rf "$kokkos_src" "$cache/extract"
  mkdir -p "$cache/extract"
  tar xf "$tarball" -C "$cache/extract" --wildcards '*/packages/kokkos/*'
  mv "$cache"/extract/*/packages/kokkos "$kokkos_src"
  rm -rf "$cache/extract"
  for p in "$repo"/tools/patches/kokkos-*.patch; do
    log "patch $(basename "$p")"
    patch -s -p1 -d "$kokkos_src" <"$p"
  done
  touch "$kokkos_src/.patched"
fi

# ---------------------------------------------------------------- Kokkos builds
build_kokkos() { # name, cmake options...
  local name=$1
  shift
  local prefix=$cache/kokkos-$name
  if [ -f "$prefix/.installed" ]; then
    log "Kokkos ($name) present in $prefix"
    return
  fi
  log "building Kokkos ($name) into $prefix"
  rm -rf "$cache/build-kokkos-$name"
  cmake -S "$kokkos_src" -B "$cache/build-kokkos-$name" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_STANDARD=17 -DBUILD_SHARED_LIBS=OFF \
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DKokkos_ENABLE_SERIAL=ON "$@" >"$cache/kokkos-$name.log"
  cmake --build "$cache/build-kokkos-$name" -j "$(nproc)" >>"$cache/kokkos-$name.log"
  cmake --install "$cache/build-kokkos-$name" >>"$cache/kokkos-$name.log"
  rm -rf "$cache/build-kokkos-$name"
  touch "$prefix/.installed"
}

build_kokkos openmp -DKokkos_ENABLE_OPENMP=ON
if [ $want_cuda -eq 1 ]; then
  export PATH=/usr/local/cuda/bin:$PATH
  build_kokkos cuda -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON \
    -DKokkos_ENABLE_CUDA_CONSTEXPR=ON -DKokkos_ARCH_HOPPER90=ON \
    -DCMAKE_CXX_COMPILER="$kokkos_src/bin/nvcc_wrapper" -DCMAKE_CXX_FLAGS=-arch=sm_90
fi
log "done (cache: $cache)"
if [ $want_cuda -eq 1 ] && [ $project_build -eq 1 ]; then exec "$repo/tools/build.sh" --cuda; fi
