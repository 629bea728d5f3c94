"""Local NED metres about an origin <-> latitude and longitude, as the position frames carry them
(NAV_FIX: GPS and USBL fixes) and as MAVLink shows them. A spherical earth and the local tangent
plane: within a few tens of kilometres of the origin the error is centimetres, below any fix's."""

from __future__ import annotations

import math

EARTH_RADIUS = 6_371_000.0


class Origin:
    __slots__ = ("lat", "lon", "coslat")

    def __init__(self, lat_deg: float, lon_deg: float) -> None:
        self.lat, self.lon = lat_deg, lon_deg
        self.coslat = math.cos(math.radians(lat_deg))

    def to_ne(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        dlon = (lon_deg - self.lon + 180.0) % 360.0 - 180.0
        n = math.radians(lat_deg - self.lat) * EARTH_RADIUS
        e = math.radians(dlon) * EARTH_RADIUS * self.coslat
        return n, e

    def to_latlon(self, north: float, east: float) -> tuple[float, float]:
        lat = self.lat + math.degrees(north / EARTH_RADIUS)
        lon = self.lon + math.degrees(east / (EARTH_RADIUS * self.coslat)) if self.coslat > 1e-9 else self.lon
        lon = (lon + 180.0) % 360.0 - 180.0
        return lat, lon
