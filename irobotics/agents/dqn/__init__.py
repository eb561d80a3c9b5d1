"""Dueling double DQN (torchrl) for the homeostatic robot, and its baselines."""
