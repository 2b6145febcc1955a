#!/usr/bin/env bash
# Install terra from BUILD_DIR into a temporary prefix, build tests/consumer against it with
# find_package(terra), and run it on the installed models.
set -euo pipefail
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer" "$work/prefix/share/terra/models"
"$work/build/c_consumer" "$work/prefix/share/terra/models"
"$work/build/runtime_consumer" "$work/durable.txt"
"$work/build/components_consumer" "$work/prefix/share/terra/models"
test -x "$work/prefix/bin/terra"
"$work/prefix/bin/terra" solve --load 1000 --slip 0.2 --json > /dev/null
echo "consumer project: 1 passed, 0 failed"
