"""Omni-directional mobile robot (Yu and Chen, iRobotics 2(3), 2019): closed-loop simulation, scenarios and ISE
(eq. 31), the residual env. The plant is :mod:`irobotics.robots.omni.plant`, the controllers
:mod:`irobotics.control.omni`."""
