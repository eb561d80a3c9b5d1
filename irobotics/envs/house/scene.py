"""MJCF of a house with the robot, built with ``mujoco.MjSpec``: textured walls, floor and furniture
(:mod:`.layout`, :mod:`.textures`), a mocap robot body (the base's pose is set by the kinematics of
:mod:`irobotics.robots.diff_drive.kinematics`; the simulator only renders and casts rays), its RGB-D
camera (intrinsics of Table X through MuJoCo's ``focal_pixel`` / ``principal_pixel``) and a 2-D LIDAR of
``lidar_beams`` rangefinders in the base's horizontal plane (TurtleBot3's LDS-01: 360 beams, 0.12-3.5 m).

MuJoCo's principal point: a camera with ``principal_pixel = p`` images the optical axis at pixel
(W/2 - 0.5 - p_x, H/2 - 0.5 - p_y) (measured; pixel centres at integer coordinates), so p = (W/2 - 0.5 - cx,
H/2 - 0.5 - cy). ``tests/test_house.py`` checks the projection of a rendered marker against the pinhole model.
"""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from irobotics.envs.house.layout import House
from irobotics.envs.house.textures import floor_texture, texture
from irobotics.robots.diff_drive.camera import CameraIntrinsics

ROBOT_BODY = "robot"
CAMERA = "rgbd"


def _quat_wxyz(R: np.ndarray) -> list[float]:
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return [w, x, y, z]


def _add_texture(spec, name: str, img: np.ndarray) -> None:
    t = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=img.shape[1], height=img.shape[0], nchannel=3)
    t.data = np.ascontiguousarray(img).tobytes()
    m = spec.add_material(name=name, texuniform=False, texrepeat=[1.0, 1.0])
    m.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name


def _skin(spec, body, name: str, p, base, rng, px_per_m: float, skin: float = 0.0005) -> None:
    """Thin textured boxes on the vertical faces and the top of a box part, each with a texture of its own,
    stretched once over the face at about ``px_per_m`` pixels per metre (MuJoCo maps a 2-D texture once per face
    of a box; one texture per face keeps every face unique)."""
    (cx, cy, cz), (hx, hy, hz) = p.center, p.half
    faces = [((cx + hx + skin, cy, cz), (skin, hy, hz), (2 * hz, 2 * hy)), ((cx - hx - skin, cy, cz), (skin, hy, hz), (2 * hz, 2 * hy)),
             ((cx, cy + hy + skin, cz), (hx, skin, hz), (2 * hz, 2 * hx)), ((cx, cy - hy - skin, cz), (hx, skin, hz), (2 * hz, 2 * hx))]
    if p.category != "wall":
        faces.append(((cx, cy, cz + hz + skin), (hx, hy, skin), (2 * hy, 2 * hx)))
    for k, (pos, half, (fh, fw)) in enumerate(faces):
        if min(fh, fw) < 0.06:  # legs and thin edges: plain colour
            continue
        tname = f"{name}_f{k}"
        shapes = int(np.clip(40 * fh * fw, 6, 600))
        _add_texture(spec, tname, texture(rng, (int(np.clip(px_per_m * fh, 16, 1024)), int(np.clip(px_per_m * fw, 16, 2048))), shapes, base,
                                          max_shape=int(0.2 * px_per_m)))
        body.add_geom(name=tname, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half), pos=list(pos), material=tname,
                      contype=0, conaffinity=0)


def build_model(house: House, cam: CameraIntrinsics, T_base_cam: np.ndarray, *, lidar_beams: int = 360,
                lidar_height: float = 0.18, lidar_range: float = 3.5, n_materials: int = 8, tex_size: int = 256,
                robot_radius: float = 0.15, robot_height: float = 0.2, px_per_m: float = 160.0) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    spec.modelname = f"house_{house.seed}"
    spec.visual.global_.offwidth = max(640, cam.width)
    spec.visual.global_.offheight = max(480, cam.height)
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.4, 0.4, 0.4]
    spec.visual.quality.shadowsize = 0
    rng = np.random.default_rng([house.seed, 7])
    t = spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D, width=1024, height=1024, nchannel=3)
    t.data = floor_texture(rng, 1024).tobytes()
    floor = spec.add_material(name="floor", texuniform=True, texrepeat=[0.25, 0.25])  # one tile per 4 m
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    w = spec.worldbody
    w.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[house.length, house.width, 0.1],
               pos=[house.length / 2, house.width / 2, 0.0], material="floor")
    for k, light_xy in enumerate([(house.length * a, house.width * b) for a in (0.25, 0.75) for b in (0.3, 0.7)]):
        w.add_light(name=f"light{k}", pos=[light_xy[0], light_xy[1], house.wall_height - 0.1], dir=[0, 0, -1],
                    diffuse=[0.35, 0.35, 0.35], castshadow=False)
    palette = np.random.default_rng([house.seed, 8]).uniform(70, 200, (n_materials, 3))
    for i, p in enumerate(house.parts):
        base = palette[p.material % n_materials]
        if p.kind == "box":
            w.add_geom(name=f"{p.category}{i}", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(p.half), pos=list(p.center),
                       rgba=[*(base / 255), 1.0])
            _skin(spec, w, f"{p.category}{i}", p, base, rng, px_per_m)
        else:
            name = f"{p.category}{i}"
            _add_texture(spec, name, texture(rng, (int(np.clip(px_per_m * 2 * p.half[2], 32, 512)),
                                                   int(np.clip(px_per_m * 2 * np.pi * p.half[0], 32, 1024))), 30, base,
                                                  max_shape=int(0.1 * px_per_m)))
            w.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[p.half[0], p.half[2], 0],
                       pos=list(p.center), material=name)
    robot = w.add_body(name=ROBOT_BODY, mocap=True)
    robot.add_geom(name="chassis", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[robot_radius, robot_height / 2, 0],
                   pos=[-0.05, 0, robot_height / 2 + 0.01], rgba=[0.2, 0.2, 0.25, 1], contype=0, conaffinity=0)
    # camera: MuJoCo's camera frame is x right, y up, looking along -z; the optical frame is x right, y down, z forward
    R_cam = T_base_cam[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    c = robot.add_camera(name=CAMERA, pos=list(T_base_cam[:3, 3]), quat=_quat_wxyz(R_cam))
    c.resolution = [cam.width, cam.height]
    c.sensor_size = [cam.width * 1e-3, cam.height * 1e-3]
    c.focal_pixel = [cam.fx, cam.fy]
    c.principal_pixel = [cam.width / 2 - 0.5 - cam.cx, cam.height / 2 - 0.5 - cam.cy]
    for k in range(lidar_beams):
        a = 2 * np.pi * k / lidar_beams
        z = np.array([np.cos(a), np.sin(a), 0.0])
        y = np.array([-np.sin(a), np.cos(a), 0.0])
        R = np.stack([np.cross(y, z), y, z], axis=1)
        robot.add_site(name=f"lidar{k}", pos=[0.0, 0.0, lidar_height], quat=_quat_wxyz(R), size=[0.005, 0, 0])
        sens = spec.add_sensor(name=f"range{k}", type=mujoco.mjtSensor.mjSENS_RANGEFINDER, objtype=mujoco.mjtObj.mjOBJ_SITE,
                               objname=f"lidar{k}", cutoff=lidar_range)
        sens.intprm[0] = 1 << int(mujoco.mjtRayDataField.mjRAYDATA_DIST)  # output the distance only
    return spec.compile()
