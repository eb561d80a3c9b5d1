"""Laser-line terrain detection (Hwang and Hwang 2019): pattern generator and ``irobotics/TerrainPatrol-v0``."""
