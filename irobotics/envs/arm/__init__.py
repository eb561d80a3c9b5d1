"""Gymnasium environments of the HIWIN RA605 arm (Tsai et al., iRobotics 2(3), 2019): force regulation, surface
tracking, compliance teaching. The arm model is :mod:`irobotics.robots.ra605`, the controllers
:mod:`irobotics.control.arm`."""
