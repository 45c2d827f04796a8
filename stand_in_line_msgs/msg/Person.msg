# A person as the stereo people detector sees them (paper Sec. 3.1, Table 1; drawn as its Figure 8).
# The frame is the header's of the enclosing PersonArray or LineState (REP-103: x forward, y left,
# z up); SI units throughout.

geometry_msgs/Point position  # [m] centre of the chest ellipse (the body centre); z = 0, the floor
float64 facing                # [rad] direction the person's front points, 0 along +x, in (-pi, pi]
float64 chest_height          # [m] height above the floor of the chest slice (20 cm below the neck)
float64 head_height           # [m] top of the head above the floor
geometry_msgs/Point head      # [m] centre of the head circle; z = head_height
float64 chest_axis            # [rad] direction of the chest ellipse's major axis (across the shoulders), [0, pi)
uint32 points                 # distance-map cells in the person's cluster
float64 confidence            # [0, 1] how sure the detector is (1 = a full chest rim voted); 0 = unknown
# Row-major 3x3 covariance of (x, y, facing) [m^2, m rad, rad^2]; all zeros = unknown.
float64[9] covariance
# The same person for consumers that fuse poses (as spencer_tracking_msgs/DetectedPerson carries
# them): position and facing as a pose (orientation = the facing about +z) with the covariance
# above in its x, y and yaw entries; z, roll and pitch are not measured (a person stands upright
# on the floor) and carry a variance of 99999, spencer's convention for an unmeasured axis. All
# zeros when the covariance above is unknown.
geometry_msgs/PoseWithCovariance pose
