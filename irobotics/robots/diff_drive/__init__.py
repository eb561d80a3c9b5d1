"""TurtleBot3-sized differential-drive robot with an RGB-D camera and a 2-D LIDAR (Alban, Chen, Lin,
iRobotics 2(3), 2019, Tables VIII-XII): unicycle kinematics (:mod:`.kinematics`), the camera's intrinsics and
mounting (:mod:`.camera`, Table X) and the depth sensor's noise model (:mod:`.depth_noise`)."""

from irobotics.robots.diff_drive.camera import CameraIntrinsics, camera_mount, intrinsics_for
from irobotics.robots.diff_drive.depth_noise import DepthNoise
from irobotics.robots.diff_drive.kinematics import DiffDrive

__all__ = ["CameraIntrinsics", "DepthNoise", "DiffDrive", "camera_mount", "intrinsics_for"]
