"""Table II of Cai, Kao, Lin reproduced by the EPSG:3826 conversion; round trip; fixes outside the zone refused."""

import numpy as np
import pytest

from irobotics.datasets.paper_route import ORDER, landmark_lonlat, landmark_xy_printed, resample_route, route_polyline
from irobotics.errors import DataError
from irobotics.estimation.geodesy import from_twd97, to_twd97


def test_table_ii_is_reproduced():
    ll = landmark_lonlat()
    xy = to_twd97(ll[:, 0], ll[:, 1])
    err = np.linalg.norm(xy - landmark_xy_printed(), axis=1)
    assert err.max() < 0.03, dict(zip(ORDER, err.round(3)))
    # a wrong projection (zone 119, EPSG:3825 / UTM 51N) is far off: the test can fail
    from pyproj import Transformer

    x, y = Transformer.from_crs(4326, 3825, always_xy=True).transform(ll[:, 0], ll[:, 1])
    assert np.linalg.norm(np.c_[x, y] - landmark_xy_printed(), axis=1).min() > 1000


def test_round_trip():
    ll = landmark_lonlat()
    np.testing.assert_allclose(from_twd97(to_twd97(ll[:, 0], ll[:, 1])), ll, atol=1e-9)


@pytest.mark.parametrize("lon,lat", [(2.35, 48.85), (120.48, np.nan), (200.0, 23.5)])
def test_bad_fixes_are_refused(lon, lat):
    with pytest.raises(DataError):
        to_twd97(lon, lat)


def test_route_is_a_closed_loop():
    poly = route_polyline()
    assert np.allclose(poly[0], poly[-1]) and np.allclose(poly[0], 0)
    length = np.linalg.norm(np.diff(poly, axis=0), axis=1).sum()
    assert 150 < length < 300
    pts = resample_route(poly, 0.5)
    step = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert step.max() < 0.51 and len(pts) > 0.9 * length / 0.5
