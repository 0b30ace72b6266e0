#!/usr/bin/env bash
# usage: out_of_tree_example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/lvo include/lvo/sdk/abi.h include/lvo/sdk/plugin.hpp lib/cmake/lvo_sdk/lvo_sdkConfig.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: install lacks $f"; exit 1; }
done
ls "$work"/prefix/lib*/lvo/plugins/lvo_rejector_none.so > /dev/null || { echo "FAIL: no plugins installed"; exit 1; }

cmake -S "$src/sdk/examples/range_gate" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/example" > "$work/build.log" || { cat "$work/build.log"; exit 1; }

lvo="$work/prefix/bin/lvo"
described=$(LVO_PLUGIN_PATH="$work/example" "$lvo" plugins describe range_gate)
echo "$described"
grep -q "max_range_change_m" <<< "$described" || { echo "FAIL: parameter schema not shown"; exit 1; }
grep -q "$work/example" <<< "$described" || { echo "FAIL: plugin not loaded from LVO_PLUGIN_PATH"; exit 1; }

# The installed lvo uses its own plugins (not the build tree's) and the example in a pipeline.
listing=$(LVO_PLUGIN_PATH="$work/example" "$lvo" plugins 2>&1)
grep -q "$work/prefix" <<< "$listing" || { echo "FAIL: installed lvo does not use installed plugins"; echo "$listing"; exit 1; }
sed 's/plugin: ransac/plugin: range_gate/' "$src/configs/orb_intensity.yaml" > "$work/gate.yaml"
LVO_PLUGIN_PATH="$work/example" "$lvo" check "$work/gate.yaml"
echo "out-of-tree example: ok"
