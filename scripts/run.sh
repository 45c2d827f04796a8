#!/usr/bin/env bash
# The main job: installs what is needed, builds, detects the people of the shipped stereo sample
# (paper Table 1: JSON, and the overlay picture build/overlay.png), then runs one simulated
# coffee errand (Table 2) in the quiet foyer (data/scenarios/coffee_quiet.yaml), printing its
# steps and writing build/coffee_run.png. Arguments go to `sil coffee-run` and override that
# (e.g. --scenario data/scenarios/coffee.yaml --seed K). The default coffee.yaml (a line at the
# kiosk) is not used here yet: its seed 1 is not delivered (localization is ~1 m off on arrival
# in the foyer; see the README).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"${SIL_ROOT}/scripts/deps.sh"
sil_configure_and_build sil
sample="${SIL_ROOT}/data/samples/two_people"
"${SIL_BUILD}/devel/lib/stand_in_line/sil" detect --left "${sample}/left.png" \
  --right "${sample}/right.png" --calib "${sample}" --camera-height 1.4 \
  --truth "${sample}/truth.json" --overlay "${SIL_BUILD}/overlay.png"
echo "overlay written to ${SIL_BUILD}/overlay.png" >&2
"${SIL_BUILD}/devel/lib/stand_in_line/sil" coffee-run --root "${SIL_ROOT}" \
  --scenario "${SIL_ROOT}/data/scenarios/coffee_quiet.yaml" --trace "${SIL_BUILD}/coffee_run.png" "$@"
