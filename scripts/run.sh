#!/usr/bin/env bash
# The main job: installs what is needed, builds, and detects the people of the shipped sample
# (paper Table 1), printing them as JSON and writing the overlay picture build/overlay.png.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"${SIL_ROOT}/scripts/deps.sh"
sil_configure_and_build sil
sample="${SIL_ROOT}/data/samples/two_people"
"${SIL_BUILD}/devel/lib/stand_in_line/sil" detect --left "${sample}/left.png" \
  --right "${sample}/right.png" --calib "${sample}" --camera-height 1.4 \
  --truth "${sample}/truth.json" --overlay "${SIL_BUILD}/overlay.png" "$@"
echo "overlay written to ${SIL_BUILD}/overlay.png" >&2
