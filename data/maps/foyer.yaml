# The building foyer with the kiosk, a corridor and an office (see README.md in this folder).
image: foyer.pgm
resolution: 0.05
origin: [-1.0, -1.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
