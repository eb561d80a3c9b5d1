"""2-D indoor occupancy-grid mapping from an RGB-D camera (Alban, Chen, Lin, iRobotics 2(3), 2019, Fig. 2): each
module is a library object usable without the simulator.

- :mod:`.frontend`: RGB-D visual SLAM front end (ORB features, PnP RANSAC frame-to-keyframe tracking,
  keyframes, relocalization), :mod:`.place_recognition` (bag of binary words, loop candidates) and
  :mod:`.pose_graph` (GTSAM) -- the role of ORB-SLAM2 (eqs. 1-3);
- :mod:`.tf`: the transformation broadcaster's step, camera pose to the base frame (ROS axes);
- :mod:`.scan`: depth image to laser scan (depthimage_to_laserscan, Table V) and the height-band projection;
- :mod:`.grid`: the log-odds occupancy grid (Table I, eqs. 8-11) and the map creator's update rules (Table VI);
- :mod:`.map_io`: map_server's PGM + YAML (and a PNG); :mod:`.octomap3d`: the optional 3-D OctoMap;
- :mod:`.odometry_peer`: Open3D's RGB-D odometry, chained (the odometry peer);
- :mod:`.metrics`: ATE / RPE of trajectories and occupied-cell F1, obstacle recall, false occupied of maps.
"""
