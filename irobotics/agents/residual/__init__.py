"""Learned residual on top of the omni robot's fuzzy SMC (SB3 SAC), and the same SAC without the SMC."""
