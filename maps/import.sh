#!/usr/bin/env bash
# Re-create the bundled real-map scenarios (swarmphys/scenario/bundled/<name>.toml) from the original
# ROS maps in this folder. Run from anywhere: bash maps/import.sh
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
source "$ROOT/scripts/setup.sh"
cd "$ROOT"   # paths in the files' header comments stay repository-relative
SP="$ROOT/.venv/bin/swarmphys"
OUT="swarmphys/scenario/bundled"
"$SP" import-map maps/gdc-3ne/3ne.yaml --name gdc-3ne \
  --description "Real office floor: UT Austin GDC 3rd floor NE wing (ROS SLAM map, BSD)" --radius 0.1 --visibility 2.5 --out "$OUT/gdc-3ne.toml"
"$SP" import-map maps/aws-hospital/hospital.yaml --name aws-hospital \
  --description "Hospital: AWS RoboMaker hospital world (ROS SLAM map, MIT-0)" --radius 0.1 --visibility 2.5 \
  --free-thresh 0.196 --out "$OUT/aws-hospital.toml"
"$SP" import-map maps/ipa-apartment/map.yaml --name ipa-apartment \
  --description "Apartment: Fraunhofer IPA test apartment (ROS map, Apache-2.0)" --radius 0.1 --visibility 2.0 \
  --out "$OUT/ipa-apartment.toml"
"$SP" import-map maps/aws-bookstore/map.yaml --name aws-bookstore \
  --description "Furnished bookstore: AWS RoboMaker bookstore world (ROS SLAM map, MIT-0)" --radius 0.1 --visibility 1.5 \
  --out "$OUT/aws-bookstore.toml"
