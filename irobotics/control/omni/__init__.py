"""Analytic controllers of the omni-directional robot: T-S fuzzy model and PDC by LMIs (:mod:`.ts_fuzzy`), T-S
fuzzy sliding-mode control (:mod:`.smc`)."""
