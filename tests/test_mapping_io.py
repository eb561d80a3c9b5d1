"""Map files in map_server's format and TUM RGB-D sequences: round trips and refusals."""

import numpy as np
import pytest
import yaml

from irobotics.datasets.tum_rgbd import SequenceWriter, read_sequence, read_trajectory, write_trajectory
from irobotics.errors import DataError
from irobotics.mapping.map_io import load_map, save_map


def test_map_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    data = rng.choice(np.array([-1, 0, 100], np.int8), size=(37, 53))
    pgm, yml = save_map(tmp_path / "m", data, 0.05, (-0.5, -0.25, 0.0))
    meta = yaml.safe_load(yml.read_text())
    assert meta["image"] == "m.pgm" and meta["resolution"] == 0.05 and meta["origin"] == [-0.5, -0.25, 0.0]
    assert pgm.read_bytes().startswith(b"P5") and (tmp_path / "m.png").is_file()
    back = load_map(yml)
    np.testing.assert_array_equal(back.data, data)
    assert back.origin == (-0.5, -0.25, 0.0)
    # map_saver's pixel values, top row = largest y
    px = np.frombuffer(pgm.read_bytes()[-data.size:], np.uint8).reshape(data.shape)
    assert px[-1, 0] == {-1: 205, 0: 254, 100: 0}[int(data[0, 0])]


def test_map_refusals(tmp_path):
    with pytest.raises(DataError, match="100, 0 or -1"):
        save_map(tmp_path / "bad", np.full((3, 3), 50), 0.05)
    assert not list(tmp_path.iterdir())  # nothing written half
    (tmp_path / "x.pgm").write_bytes(b"\x89PNG not a pgm")
    (tmp_path / "x.yaml").write_text("image: x.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(DataError, match="not a binary PGM"):
        load_map(tmp_path / "x.yaml")
    (tmp_path / "y.yaml").write_text("resolution: 0.05\n")
    with pytest.raises(DataError, match="needs image"):
        load_map(tmp_path / "y.yaml")


def _pose(k):
    T = np.eye(4)
    c, s = np.cos(0.1 * k), np.sin(0.1 * k)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = (k, 2 * k, 0.3)
    return T


def test_tum_sequence_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    w = SequenceWriter(tmp_path / "seq")
    frames = []
    for k in range(3):
        rgb = rng.integers(0, 256, (12, 16, 3), dtype=np.uint8)
        depth = rng.uniform(0.5, 5.0, (12, 16)).astype(np.float32)
        depth[0, 0] = 0
        w.add(0.1 * k, rgb, depth, _pose(k))
        frames.append((rgb, depth))
    root = w.close({"extra": np.arange(3)})
    seq = read_sequence(root)
    assert len(seq) == 3 and (root / "associations.txt").is_file() and (root / "extra.npy").is_file()
    for k, (rgb, depth) in enumerate(frames):
        r, d = seq.frame(k)
        np.testing.assert_array_equal(r, rgb)
        np.testing.assert_allclose(d, depth, atol=0.5 / 5000 + 1e-7)
        np.testing.assert_allclose(seq.groundtruth[k], _pose(k), atol=1e-6)
    (root / "associations.txt").unlink()  # rgb.txt + depth.txt by nearest timestamp
    assert len(read_sequence(root)) == 3


def test_tum_refusals(tmp_path):
    w = SequenceWriter(tmp_path / "s")
    with pytest.raises(DataError, match="differs from rgb"):
        w.add(0.0, np.zeros((4, 4, 3), np.uint8), np.zeros((4, 5), np.float32), np.eye(4))
    w.add(0.0, np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4), np.float32), np.eye(4))
    root = w.close()
    (root / "associations.txt").write_text("0.000000 rgb/0.000000.png 0.5 depth/0.000000.png\n")
    with pytest.raises(DataError, match="apart"):
        read_sequence(root)
    with pytest.raises(DataError, match="finite 4x4"):
        write_trajectory(tmp_path / "t.txt", [0.0], [np.full((4, 4), np.nan)])
    assert not (tmp_path / "t.txt").exists()
    (tmp_path / "g.txt").write_text("0 1 2 3 0 0 0 1\n1 nan 2 3 0 0 0 1\n")
    with pytest.raises(DataError, match="line 2"):
        read_trajectory(tmp_path / "g.txt")


def test_octomap_of_a_wall(tmp_path):
    from irobotics.mapping.octomap3d import build_octomap, save_octomap
    from irobotics.robots.diff_drive.camera import intrinsics_for

    cam = intrinsics_for(80, 60)

    class Seq:  # one frame: a wall 2 m in front of the camera
        def frame(self, k):
            return np.zeros((60, 80, 3), np.uint8), np.full((60, 80), 2.0, np.float32)

    tree = build_octomap(Seq(), cam, [0], [np.eye(4)], 0.05, every=1, stride=2)
    assert tree.getNumLeafNodes() > 50
    wall = tree.search(np.array([0.0, 0.0, 2.0]))
    free = tree.search(np.array([0.0, 0.0, 1.0]))
    assert tree.isNodeOccupied(wall) and not tree.isNodeOccupied(free)
    assert save_octomap(tree, tmp_path / "m.bt").stat().st_size > 100
