"""The omni-directional mobile robot of Yu and Chen (iRobotics 2(3), 2019): plant (eqs. 9-11), RK4 integration."""
