# The rviz screenshot rostest (test/ros/rviz_screenshot.test): a line of three at the kiosk,
# served slowly (the line stays), the robot 2 m north-west of it looking at it.
map: data/maps/foyer.yaml
service_points:
  - name: kiosk
    pose: [34.9, 4.5, 0.0]
    line_direction: 3.14159265
    people_in_line: 3
    service_time_s: [300, 400]
robot: {start: [32.6, 6.3, -0.9]}
task: line
time_limit_s: 600
seed: 1
