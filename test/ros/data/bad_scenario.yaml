# A scenario with a misspelled key (people_in_lin): the sim node must stop at start-up.
map: data/maps/foyer.yaml
service_points:
  - name: kiosk
    pose: [34.9, 4.5, 0.0]
    people_in_lin: 2
robot: {start: [31.0, 6.2, 0.0]}
