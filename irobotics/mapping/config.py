"""Parameters of the mapping pipeline (Alban et al., Tables V, VI, XI), one dataclass per module; the env
config :class:`irobotics.envs.house.config.HouseConfig` nests them as ``env.slam``, ``env.scan``, ``env.grid``."""

from __future__ import annotations

from dataclasses import dataclass

from irobotics.errors import check


@dataclass
class SlamConfig:
    n_features: int = 1200  # ORB features per image (Table XI nFeatures, virtual environment)
    scale_factor: float = 1.2  # ORB pyramid (ORB-SLAM2's defaults)
    n_levels: int = 8
    fast_threshold: int = 12
    depth_min: float = 0.3  # features used with depth in [depth_min, depth_max] m (ThDepth plays this role)
    depth_max: float = 6.0
    ratio: float = 0.8  # Lowe's ratio test on Hamming distances
    pnp_reproj_px: float = 2.0  # PnP RANSAC inlier threshold at 640 px width (scaled with the image width)
    pnp_iterations: int = 200
    min_inliers: int = 30  # fewer PnP inliers: tracking lost (relocalize against the keyframes or report)
    kf_min_inliers: int = 80  # a new keyframe when the inliers against the current one drop under this ...
    kf_inlier_ratio: float = 0.6  # ... or under this share of the keyframe's first tracked frame's inliers ...
    kf_translation: float = 0.25  # ... or the camera moved this far (m) ...
    kf_rotation_deg: float = 12.0  # ... or turned this much since the keyframe
    loop_closure: bool = True
    vocabulary_words: int = 256  # words of the bag of binary words (k-means on the first keyframes' descriptors)
    vocabulary_keyframes: int = 15
    loop_min_gap: int = 12  # keyframes between a keyframe and its loop candidates
    loop_min_score: float = 0.25  # cosine similarity of tf-idf vectors
    loop_min_inliers: int = 60  # geometric check of a loop candidate (PnP RANSAC inliers)
    loop_candidates: int = 3  # best-scoring candidates checked per keyframe
    loop_max_edges: int = 1  # loop edges kept per keyframe (of the candidates that pass)
    covisibility_links: int = 2  # edges from a new keyframe to the keyframes before its reference
    ba_window: int = 5  # local bundle adjustment of the latest keyframes at each new keyframe (0: off) ...
    ba_fixed: int = 2  # ... with this many keyframes before them held fixed
    ba_sigma_px: float = 1.0  # pixel noise of the BA's stereo measurements at 640 px width (scaled with the width)
    ba_baseline: float = 2.0  # virtual stereo baseline (m) that turns a feature's depth into a disparity
    ba_iterations: int = 6
    global_ba: bool = True  # after loop closures: a full BA of every keyframe and map point at the end of the run
    global_ba_iterations: int = 10
    ba_worker: bool = False  # run the local BA in a worker process beside the tracking (same results as inline)
    feature_thread: bool = True  # RGBDSlam.track_stream: the next frame's ORB features in a thread beside the tracking (same results)
    ba_solver: str = "schur"  # the BA's LM: 'schur' (compiled Schur-complement LM, irobotics.mapping.schur_lm) or 'gtsam'
    planar_sigma_z: float = 0.0  # ground robot on a flat floor: keyframes' base height held within this (m) in the pose graph (0: off) ...
    planar_sigma_tilt_deg: float = 0.5  # ... and their roll and pitch within this (deg); needs the camera's mounting
    odom_sigma_t: float = 0.01  # pose-graph noise of keyframe-to-keyframe edges (m, rad)
    odom_sigma_r: float = 0.005
    loop_sigma_t: float = 0.02
    loop_sigma_r: float = 0.01

    def __post_init__(self) -> None:
        check(self.n_features >= 50, "env.slam.n_features", f"must be >= 50, got {self.n_features}")
        check(0 < self.depth_min < self.depth_max, "env.slam.depth_min", "needs 0 < depth_min < depth_max")
        check(0 < self.ratio <= 1, "env.slam.ratio", f"must be in (0, 1], got {self.ratio}")
        check(self.min_inliers >= 6, "env.slam.min_inliers", f"PnP needs >= 6 points, got {self.min_inliers}")
        check(self.kf_min_inliers > self.min_inliers, "env.slam.kf_min_inliers", "must exceed env.slam.min_inliers")
        check(self.ba_window >= 0, "env.slam.ba_window", f"must be >= 0, got {self.ba_window}")
        check(self.ba_fixed >= 1, "env.slam.ba_fixed", f"must be >= 1, got {self.ba_fixed}")
        check(self.ba_sigma_px > 0 and self.ba_baseline > 0, "env.slam.ba_sigma_px", "ba_sigma_px and ba_baseline must be > 0")
        check(self.ba_iterations >= 1, "env.slam.ba_iterations", f"must be >= 1, got {self.ba_iterations}")
        check(self.ba_solver in ("schur", "gtsam"), "env.slam.ba_solver", f"must be 'schur' or 'gtsam', got {self.ba_solver!r}")
        check(self.vocabulary_words >= 8, "env.slam.vocabulary_words", f"must be >= 8, got {self.vocabulary_words}")
        check(self.planar_sigma_z >= 0, "env.slam.planar_sigma_z", f"must be >= 0 (0: off), got {self.planar_sigma_z}")
        check(self.planar_sigma_tilt_deg > 0, "env.slam.planar_sigma_tilt_deg", f"must be > 0, got {self.planar_sigma_tilt_deg}")
        for f in ("odom_sigma_t", "odom_sigma_r", "loop_sigma_t", "loop_sigma_r", "pnp_reproj_px", "kf_translation", "kf_rotation_deg"):
            check(getattr(self, f) > 0, f"env.slam.{f}", f"must be > 0, got {getattr(self, f)}")


@dataclass
class ScanConfig:
    """Depth image to laser scan (Table V; Table XI's values: scan_height 10 px virtual / 50 real, range_min
    0.4 / 0.11 m, range_max 15 / 3 m) and the height-band projection."""

    scan_height: int = 10  # rows around the optical centre's row (depthimage_to_laserscan)
    range_min: float = 0.3
    range_max: float = 3.5
    band_z_min: float = 0.05  # height band (world z, m) whose points are obstacles; below it: floor (free space)
    band_z_max: float = 0.8
    band_stride: int = 4  # every stride-th row and column of the depth image enters the height band
    band_range_max: float = 3.5  # the height band uses depth points within this range (m) of the camera
    projection: str = "band"  # band | row: what the SLAM map uses

    def __post_init__(self) -> None:
        check(self.scan_height >= 1, "env.scan.scan_height", f"must be >= 1, got {self.scan_height}")
        check(0 <= self.range_min < self.range_max, "env.scan.range_min", "needs 0 <= range_min < range_max")
        check(self.band_z_min < self.band_z_max, "env.scan.band_z_min", "needs band_z_min < band_z_max")
        check(self.range_min < self.band_range_max, "env.scan.band_range_max", "needs range_min < band_range_max")
        check(self.band_stride >= 1, "env.scan.band_stride", f"must be >= 1, got {self.band_stride}")
        check(self.projection in ("band", "row"), "env.scan.projection", f"must be band or row, got {self.projection!r}")


@dataclass
class GridConfig:
    """The 2-D OGM creator (Table I, eqs. 8-11; Table VI's update rules)."""

    resolution: float = 0.05  # m per cell
    p_prior: float = 0.5  # p(m_i), eq. (11): l_0
    p_occ: float = 0.8  # inverse sensor model at the hit, eq. (10)
    p_free: float = 0.4  # inverse sensor model along the beam
    l_min: float = -4.0  # clamping of the log-odds
    l_max: float = 4.0
    occupied_thresh: float = 0.65  # map_server: p >= occupied_thresh -> 100
    free_thresh: float = 0.196  # map_server: p <= free_thresh -> 0, else -1
    linear_update: float = 0.05  # Table VI: a scan is processed after this much travel (m) ...
    angular_update: float = 0.05  # ... or this much rotation (rad) since the last processed one
    temporal_update: float = -1.0  # ... or after this many s (-1: never by time)

    def __post_init__(self) -> None:
        check(self.resolution > 0, "env.grid.resolution", f"must be > 0, got {self.resolution}")
        for f in ("p_prior", "p_occ", "p_free"):
            check(0 < getattr(self, f) < 1, f"env.grid.{f}", f"must be in (0, 1), got {getattr(self, f)}")
        check(self.p_occ > self.p_prior > self.p_free, "env.grid.p_occ", "needs p_occ > p_prior > p_free")
        check(self.l_min < 0 < self.l_max, "env.grid.l_min", "needs l_min < 0 < l_max")
        check(0 < self.free_thresh < self.occupied_thresh < 1, "env.grid.free_thresh", "needs 0 < free_thresh < occupied_thresh < 1")
        check(self.linear_update >= 0 and self.angular_update >= 0, "env.grid.linear_update", "update thresholds must be >= 0")
