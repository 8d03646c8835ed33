#!/usr/bin/env bash
# Packs the CUDA build into a self-contained folder for a GPU node without network:
# the icedem and test binaries (Kokkos linked statically), the CUDA runtime they link, the cases
# and a run-tests.sh that runs the whole suite there.
#   tools/gpu_bundle.sh [DIR]     (default DIR: gpu-bundle/; builds build-cuda/ first if needed)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dest=${1:-$repo/gpu-bundle}
"$repo/tools/build.sh" --cuda >&2
rm -rf "$dest"
mkdir -p "$dest/lib"
cp "$repo/build-cuda/icedem" "$repo/build-cuda/tests/icedem_tests" "$dest/"
cp -r "$repo/cases" "$dest/cases"
cp "$repo/tools/hsva_sweep.sh" "$repo/tools/ensemble.sh" "$repo/tools/segments.sh" "$repo/tools/segments_watch.sh" \
  "$repo/tools/experiments.sh" "$repo/tools/case_variant.py" "$repo/tools/experiments_table.py" \
  "$repo/tools/device_experiments.sh" "$repo/tools/device_final.sh" "$repo/tools/device_batch.sh" "$repo/tools/plot_sweep.py" "$dest/"
# Every shared library the binaries need beyond the C/C++ runtime (the CUDA runtime, HDF5's
# compression and transfer libraries), so the node needs nothing but its GPU driver.
for lib in $(ldd "$repo/build-cuda/icedem" "$repo/build-cuda/tests/icedem_tests" | awk '/=> \// {print $3}' | sort -u); do
  case $(basename "$lib") in
  libc.so* | libm.so* | libdl.so* | libpthread.so* | librt.so* | libstdc++.so* | libgcc_s.so* | ld-linux*) ;;
  *) cp -L "$lib" "$dest/lib/" ;;
  esac
done
cat >"$dest/run-tests.sh" <<'EOS'
#!/usr/bin/env bash
# Runs the icedem test suite on this node's GPU from the bundle folder.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export LD_LIBRARY_PATH=$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export ICEDEM_BINARY=$here/icedem ICEDEM_SOURCE_DIR=$here
cd "$here"
exec ./icedem_tests "$@"
EOS
cat >"$dest/icedem.sh" <<'EOS'
#!/usr/bin/env bash
# Runs icedem from the bundle folder with its CUDA runtime.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export LD_LIBRARY_PATH=$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
exec "$here/icedem" "$@"
EOS
chmod +x "$dest/run-tests.sh" "$dest/icedem.sh"
echo "bundle in $dest ($(du -sh "$dest" | cut -f1))"
