#!/bin/sh
# The layering of the build under test (docs/DESIGN.md, Layers and names): no cycle between
# objects, every export named after its file, no use against the layers. The findings of
# scripts/check_layering.sh name the objects and symbols; the script's own test is
# layering_script.sh.
out=$(sh scripts/check_layering.sh "${BUILD:-build}" 2>&1) || { printf '%s\n' "$out"; exit 1; }
