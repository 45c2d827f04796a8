# sim rostest (speech): one person being served at the kiosk, the robot 1.3 m behind them, facing
# their back; asked "are you in line?" they answer yes.
map: data/maps/foyer.yaml
service_points:
  - name: kiosk
    pose: [34.9, 4.5, 0.0]
    line_direction: 3.14159265
    people_in_line: 1
    service_time_s: [500, 600]
robot: {start: [33.6, 4.5, 0.0]}
task: line
time_limit_s: 600
seed: 1
