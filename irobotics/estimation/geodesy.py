"""GPS latitude / longitude to the plane coordinates of Cai, Kao, Lin (iRobotics 2(3), 2019), Table II.

Table II's X-Y are TWD97 / TM2 zone 121 coordinates (EPSG:3826: transverse Mercator on GRS80, central meridian
121 E, scale 0.9999, false easting 250 km) of the WGS84 longitude / latitude. :func:`to_twd97` converts with
pyproj (``always_xy``: longitude first) and reproduces every landmark of Table II to about 2 cm
(``tests/test_estimation_geodesy.py``); :func:`from_twd97` is its inverse. :func:`to_local` turns plane
coordinates into metres about an origin (the frame the filters run in).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from irobotics.errors import DataError

EPSG_WGS84 = 4326
EPSG_TWD97_TM2 = 3826
# the region where EPSG:3826 is defined (Taiwan main island, with a margin): a fix outside is refused
LON_RANGE = (118.0, 124.0)
LAT_RANGE = (20.0, 27.0)


@lru_cache(maxsize=2)
def _transformer(inverse: bool):
    from pyproj import Transformer

    a, b = (EPSG_TWD97_TM2, EPSG_WGS84) if inverse else (EPSG_WGS84, EPSG_TWD97_TM2)
    return Transformer.from_crs(a, b, always_xy=True)


def to_twd97(lon, lat) -> np.ndarray:
    """WGS84 longitude, latitude (degrees; scalars or arrays) -> TWD97 / TM2 zone 121 (X, Y) in metres, shape (..., 2)."""
    lon, lat = np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
    if not (np.all(np.isfinite(lon)) and np.all(np.isfinite(lat))):
        raise DataError("GPS fix: longitude / latitude must be finite numbers")
    if np.any((lon < LON_RANGE[0]) | (lon > LON_RANGE[1]) | (lat < LAT_RANGE[0]) | (lat > LAT_RANGE[1])):
        raise DataError(f"GPS fix outside the TWD97 / TM2 zone 121 area (longitude {LON_RANGE}, latitude {LAT_RANGE}): "
                        f"got longitude {np.ravel(lon)[:3].tolist()}, latitude {np.ravel(lat)[:3].tolist()}")
    x, y = _transformer(False).transform(lon, lat)
    return np.stack([np.asarray(x, dtype=float), np.asarray(y, dtype=float)], axis=-1)


def from_twd97(xy) -> np.ndarray:
    """TWD97 / TM2 (X, Y) metres, shape (..., 2) -> WGS84 (longitude, latitude) degrees, shape (..., 2)."""
    xy = np.asarray(xy, dtype=float)
    lon, lat = _transformer(True).transform(xy[..., 0], xy[..., 1])
    return np.stack([np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)], axis=-1)


def to_local(xy, origin) -> np.ndarray:
    """Plane coordinates (..., 2) minus ``origin`` (2,): metres east and north of the origin."""
    return np.asarray(xy, dtype=float) - np.asarray(origin, dtype=float)
