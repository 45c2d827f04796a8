# A straight line of three at the kiosk; the robot starts 5 m away in the foyer (line task, §3.2).
map: data/maps/foyer.yaml
service_points:
  - name: kiosk
    pose: [34.9, 4.5, 0.0]        # facing the counter (+x)
    line_direction: 3.14159265    # the line extends west
    people_in_line: 3
    service_time_s: [8, 25]
robot: {start: [30.0, 5.6, 0.0]}
task: line
time_limit_s: 400
seed: 1
