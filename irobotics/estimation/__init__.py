"""Outdoor localization (Cai, Kao, Lin, iRobotics 2(3), 2019) and beyond: the paper's EKF
(:mod:`~irobotics.estimation.paper_ekf`), a 15-state error-state EKF (:mod:`~irobotics.estimation.eskf`), GPS
conversions (:mod:`~irobotics.estimation.geodesy`), seeded sensor degradation
(:mod:`~irobotics.estimation.degradation`), the KITTI runs batched over Monte Carlo seeds
(:mod:`~irobotics.estimation.kitti_fusion`) and trajectory metrics (:mod:`~irobotics.estimation.metrics`)."""

from irobotics.lazy import lazy_exports

_EXPORTS = {
    "ESKF": ".eskf",
    "ImuNoise": ".eskf",
    "PaperEKF": ".paper_ekf",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = sorted(_EXPORTS)
