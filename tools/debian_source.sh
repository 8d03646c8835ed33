#!/usr/bin/env bash
# Downloads the files of Debian's source package PACKAGE (its orig and debian tarballs, and its
# .dsc where the archive serves it) into DIR, through the archive this system's apt already uses:
# a deb-src list of its own beside them (DIR/apt), so the system's apt state is not touched.
# Without SUITE the list is the system's sources as deb-src (the same archives and suites); with
# SUITE (for example trixie) it is the system's first archive for that suite.
#   tools/debian_source.sh PACKAGE DIR [SUITE]
# Exits 1 when no orig tarball of PACKAGE is in DIR afterwards.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,8p' "$0" >&2
  exit 2
fi
package=$1 dir=$2 suite=${3:-}
apt=$dir/apt
mkdir -p "$apt/lists/partial" "$apt/cache/archives/partial" "$apt/sources.list.d"
rm -f "$apt"/sources.list.d/*
src_file=$(grep -l '^Types: *deb' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n 1 || true)
if [ -n "$suite" ]; then
  if [ -n "$src_file" ]; then
    uri=$(awk '/^URIs:/ {print $2; exit}' "$src_file")
  else
    uri=$(awk '$1 == "deb" {for (i = 2; i <= NF; ++i) if ($i ~ /^[a-z]+:\/\//) {print $i; exit}}' /etc/apt/sources.list)
  fi
  [ -n "$uri" ] || { echo "debian_source.sh: no archive in this system's apt sources" >&2; exit 1; }
  echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] $uri $suite main" >"$apt/sources.list.d/src.list"
elif [ -n "$src_file" ]; then
  sed 's/^Types: *deb$/Types: deb-src/' "$src_file" >"$apt/sources.list.d/src.sources"
else
  grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' >"$apt/sources.list.d/src.list"
fi
opts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt/sources.list.d"
  -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt/cache" -o "Debug::NoLocking=1")
apt-get "${opts[@]}" update -qq
# An archive may lack a file of the package (the .dsc): what it serves is kept.
(cd "$dir" && apt-get "${opts[@]}" source --download-only -qq "$package") || true
ls "$dir/${package}_"*.orig.tar.* >/dev/null 2>&1 ||
  { echo "debian_source.sh: no $package source package downloaded" >&2; exit 1; }
