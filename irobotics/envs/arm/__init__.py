"""HIWIN RA605 arm (Tsai et al., iRobotics 2(3), 2019): model (ra605), controllers, gymnasium envs."""
