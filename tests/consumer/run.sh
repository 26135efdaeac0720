#!/usr/bin/env bash
# Installs the build in $1 into a temporary prefix, then configures, builds and runs
# tests/consumer against it with find_package(mbtrack), and builds it again with pkg-config.
set -euo pipefail
build="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
cmake -S "$here" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix"
cmake --build "$tmp/consumer"
"$tmp/consumer/consumer"
# The same program through pkg-config (other build systems).
pc="$(find "$tmp/prefix" -name mbtrack.pc)"
flags="$(PKG_CONFIG_PATH="$(dirname "$pc")" pkg-config --cflags --libs mbtrack)"
c++ -O1 "$here/main.cc" $flags -o "$tmp/consumer_pc"
"$tmp/consumer_pc"
echo "package_consumer: ok"
