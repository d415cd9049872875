#!/usr/bin/env bash
# Installs the build into a scratch prefix, builds an out-of-tree component against the
# installed package, and runs it in the installed host.
set -eu
build="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
generator=(); command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$src" -B "$work/build" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_INSTALL_PREFIX="$prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
cmake --install "$work/build" > /dev/null
test -f "$prefix/lib/lineup/components/liblineup_greeter.so"
# The installed host finds the installed component and the installed DDS profiles by itself.
unset LINEUP_DDS_PROFILES
out="$("$prefix/bin/lineup_host" --config "$src/greeter.yaml" --domain "${LINEUP_DOMAIN:-64}" --run-for 3 2>&1)"
echo "$out"
echo "$out" | grep -q "hello barista, from a heartbeat of host 'installed'"
echo "sdk_install: OK"
