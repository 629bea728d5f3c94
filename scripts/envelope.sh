#!/usr/bin/env bash
# The envelope families of issue 15, each for every VBS strategy (docs/guidance.md "The envelope
# families"): seabed slope x speed (the map), altitude x slope, mass taken on up to the VBS's
# capacity, head and following currents, a cliff taller than the altitude, a seamount.
# Usage: scripts/envelope.sh [OUT_DIR] [WORKERS]   (about 15 min on 2 workers)
set -euo pipefail
out=${1:-out/envelope}
workers=${2:-2}
py=${PYTHON:-.venv/bin/python}
strategies=autopilot.vbs.strategy=off,coupled,guard
slope=plant.environment.seabed.components.1.slope_deg
"$py" -m sil sweep configs/scenarios/envelope/slope.yaml --grid "$slope=-30,-20,-10,0,10,20,30" \
  --grid command.speed=0.8,1.2,1.6,2.0 --grid "$strategies" --map slope_deg,speed,strategy \
  --workers "$workers" --out "$out/slope"
"$py" -m sil sweep configs/scenarios/envelope/slope.yaml --grid "$slope=-10,0,10,20" \
  --grid command.altitude=5,10,20 --grid "$strategies" --map slope_deg,altitude,strategy \
  --workers "$workers" --out "$out/altitude"
# 0.035, 0.07, 0.14 kg/s for 400 s: 14, 28 and 56 kg (the two tanks' 2 x 28 kg)
"$py" -m sil sweep configs/scenarios/env_mass_gain.yaml --grid events.0.rate=0.035,0.07,0.14 \
  --grid "$strategies" --workers "$workers" --out "$out/mass"
for sc in env_head_current env_following_current env_cliff env_seamount; do
  "$py" -m sil sweep "configs/scenarios/$sc.yaml" --grid "$strategies" --workers "$workers" --out "$out/$sc"
done
