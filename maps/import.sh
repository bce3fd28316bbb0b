#!/usr/bin/env bash
# Re-create the bundled real-map scenarios (swarmphys/scenarios/<name>.toml) from the original
# ROS maps in this folder. Run from anywhere: bash maps/import.sh
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
source "$ROOT/scripts/setup.sh"
cd "$ROOT"   # paths in the files' header comments stay repository-relative
SP="$ROOT/.venv/bin/swarmphys"
OUT="swarmphys/scenarios"
"$SP" import-map maps/gdc-3ne/3ne.yaml --name gdc-3ne --radius 0.1 --visibility 2.5 --out "$OUT/gdc-3ne.toml"
"$SP" import-map maps/aws-hospital/hospital.yaml --name aws-hospital --radius 0.1 --visibility 2.5 \
  --free-thresh 0.196 --out "$OUT/aws-hospital.toml"
"$SP" import-map maps/ipa-apartment/map.yaml --name ipa-apartment --radius 0.1 --visibility 2.0 \
  --out "$OUT/ipa-apartment.toml"
"$SP" import-map maps/aws-bookstore/map.yaml --name aws-bookstore --radius 0.1 --visibility 1.5 \
  --out "$OUT/aws-bookstore.toml"
