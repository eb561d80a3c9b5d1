"""Analytic controllers usable without an environment: ``arm`` (RA605 PID, impedance, teaching) and ``omni``
(T-S fuzzy model, LMI PDC design, T-S fuzzy SMC)."""
