# Personal space for standing in line (Nakauchi & Simmons, §2, Figure 3).
#
# Radius [m] of a person's personal space towards 0, 45, 90, ..., 315 deg relative to the front of
# the body, counter-clockwise (90 = the person's left, 180 = behind), for two cases:
#   closest:  the nearest people stand in line ("move forward until you feel uncomfortable");
#   farthest: the farthest they stand while still in line ("until another person would not cut in").
# Between the eight directions the radius is interpolated trigonometrically (smooth, periodic).
# The distance between two people A and B in line is radius(A -> B) + radius(B -> A) of the case
# (both are assumed to have the same space, §2); the robot keeps the average of the closest and
# farthest distances (§3.2).
#
# Where the numbers come from. The paper's Figure 3 radii are not in its text, so these are
# chosen, not measured. Replace them with your own: `sil personal-space fit --trials T.csv`.
#  - Shape: the paper (§2) and the cognitive-science work it cites (Hall; Sommer) say personal
#    space is roughly oval and larger towards the front. Here front > front-diagonal > side >
#    back, left/right symmetric; front:back = 1.8 (closest) and 1.6 (farthest).
#  - Scale, face to face: Hall (The Hidden Dimension, 1966) puts "personal distance" at
#    1.5-4 ft (0.45-1.2 m). Facing each other, closest = 2 x 0.36 = 0.72 m (Hall's close phase,
#    up to 0.75 m) and farthest = 2 x 0.55 = 1.10 m (inside the far phase, below 1.2 m).
#  - Scale, in a queue (the case that matters): the person behind faces the back of the person
#    ahead, so the spacing is front + back radius: closest 0.36 + 0.20 = 0.56 m, farthest
#    0.55 + 0.35 = 0.90 m, in-between 0.73 m. Observations of waiting lines report body-centre
#    spacings of roughly 0.5-0.8 m for ordinary queues, and Fruin (Pedestrian Planning and
#    Design, 1971) treats about 0.6-0.9 m as a normal, close but no-touch queue spacing
#    (figures as commonly quoted; they were not re-checked against the originals here).
#  - Figure 1a: with these values the closest-case distance of every pair of facings is at
#    least the larger farthest radius of the two (margin >= 7 mm on a 3-degree grid), so in the
#    closest case the (farthest) spaces overlap while neither person stands inside the other's
#    space; test/social/personal_space_test.cpp checks it.
#
# Directions:    0     45    90    135   180   225   270   315   [deg]
closest:       [0.36, 0.32, 0.25, 0.20, 0.20, 0.20, 0.25, 0.32]
farthest:      [0.55, 0.50, 0.40, 0.35, 0.35, 0.35, 0.40, 0.50]
