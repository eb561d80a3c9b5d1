"""Omni-directional mobile robot (Yu and Chen, iRobotics 2(3), 2019): plant (eqs. 9-11), T-S fuzzy PDC by
LMIs (eqs. 7-8, 12-26), T-S fuzzy SMC (eqs. 27-30), scenarios and ISE (eq. 31), residual env."""
