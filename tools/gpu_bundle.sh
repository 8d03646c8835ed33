#!/usr/bin/env bash
# Packs the CUDA build into a self-contained folder for a GPU node without network:
# the icedem and test binaries (Kokkos linked statically; stripped and xz-compressed, unpacked by
# the bundle's scripts on first use), the CUDA runtime they link, the cases (without their
# results/ folders), the node-side tools, and a run-tests.sh that runs the whole suite there.
# --fp32 adds the engine with the FP32 incremental state (build-cuda-fp32/) as icedem_fp32.
#   tools/gpu_bundle.sh [--fp32] [DIR]     (default DIR: gpu-bundle/; builds what is missing first)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fp32=0
dest=
for arg in "$@"; do
  case $arg in
  --fp32) fp32=1 ;;
  -*) echo "gpu_bundle.sh: unknown option '$arg' (allowed: --fp32)" >&2; exit 2 ;;
  *) dest=$arg ;;
  esac
done
dest=${dest:-$repo/gpu-bundle}
"$repo/tools/build.sh" --cuda >&2
[ $fp32 -eq 0 ] || "$repo/tools/build.sh" --cuda --fp32 -DICEDEM_BUILD_TESTS=OFF >&2
rm -rf "$dest"
mkdir -p "$dest/lib"
pack() { # pack SOURCE NAME: stripped, then xz-compressed to DIR/NAME.xz
  strip -o "$dest/$2" "$1"
  xz -T0 -6 "$dest/$2"
}
pack "$repo/build-cuda/icedem" icedem
pack "$repo/build-cuda/tests/icedem_tests" icedem_tests
[ $fp32 -eq 0 ] || pack "$repo/build-cuda-fp32/icedem" icedem_fp32
tar -C "$repo" --exclude=results -cf - cases | tar -C "$dest" -xf -
cp "$repo/tools/hsva_sweep.sh" "$repo/tools/ensemble.sh" "$repo/tools/segments.sh" "$repo/tools/segments_watch.sh" \
  "$repo/tools/experiments.sh" "$repo/tools/case_variant.py" "$repo/tools/experiments_table.py" \
  "$repo/tools/device_experiments.sh" "$repo/tools/device_final.sh" "$repo/tools/device_batch.sh" \
  "$repo/tools/device_perf.sh" "$repo/tools/plot_sweep.py" "$dest/"
# Every shared library the binaries need beyond the C/C++ runtime (the CUDA runtime, HDF5's
# compression and transfer libraries), so the node needs nothing but its GPU driver.
for lib in $(ldd "$repo/build-cuda/icedem" "$repo/build-cuda/tests/icedem_tests" | awk '/=> \// {print $3}' | sort -u); do
  case $(basename "$lib") in
  libc.so* | libm.so* | libdl.so* | libpthread.so* | librt.so* | libstdc++.so* | libgcc_s.so* | ld-linux*) ;;
  *) cp -L "$lib" "$dest/lib/" ;;
  esac
done
# The binaries are unpacked next to their .xz on first use, with xz or else Python's lzma.
cat >"$dest/unpack.sh" <<'EOS'
#!/usr/bin/env bash
# Unpacks the bundle's compressed binaries (NAME.xz -> NAME) that are not unpacked yet.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
for packed in "$here"/*.xz; do
  [ -e "$packed" ] || continue
  bin=${packed%.xz}
  [ -x "$bin" ] && continue
  if command -v xz >/dev/null 2>&1; then
    xz -dc "$packed" >"$bin.part"
  else
    python3 -c "import lzma, shutil, sys; shutil.copyfileobj(lzma.open(sys.argv[1]), open(sys.argv[2], 'wb'))" \
      "$packed" "$bin.part"
  fi && chmod +x "$bin.part" && mv "$bin.part" "$bin" || { echo "unpack.sh: cannot unpack $packed" >&2; exit 1; }
done
EOS
cat >"$dest/run-tests.sh" <<'EOS'
#!/usr/bin/env bash
# Runs the icedem test suite on this node's GPU from the bundle folder.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
"$here/unpack.sh"
export LD_LIBRARY_PATH=$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export ICEDEM_BINARY=$here/icedem ICEDEM_SOURCE_DIR=$here
cd "$here"
exec ./icedem_tests "$@"
EOS
cat >"$dest/icedem.sh" <<'EOS'
#!/usr/bin/env bash
# Runs icedem from the bundle folder with its CUDA runtime (ICEDEM_ENGINE=icedem_fp32: the FP32
# incremental state, where the bundle has it).
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
"$here/unpack.sh" || exit 1
export LD_LIBRARY_PATH=$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
exec "$here/${ICEDEM_ENGINE:-icedem}" "$@"
EOS
chmod +x "$dest/unpack.sh" "$dest/run-tests.sh" "$dest/icedem.sh"
echo "bundle in $dest ($(du -sh "$dest" | cut -f1))"
