"""The QA bot's web functions (Wu et al. 2019, Section III-C: weather, news, "google map"), on public services a
user would pick, and the locator map the robot draws offline.

* **Weather**: Open-Meteo's forecast API (no key), the place geocoded
  from the offline city data (:mod:`irobotics.apps.geo`), the robot's home city when the question names none.
* **News**: the headlines of an RSS 2.0 (or Atom) feed (BBC News by default, a feed per topic: world, technology,
  science, business, health, entertainment, sport), those naming the question's place or topic first.
* **Maps**: an OpenStreetMap link (``?mlat=..&mlon=..#map=12/../..``) for a place
  of the city data, a directions link and the great-circle distance for two places, and a locator map (PNG): the
  world's country borders (``countryinfo``'s polygons, equirectangular) with the place's country highlighted and
  a dot on the place, drawn offline with OpenCV. A place the city data lacks ("the train station") is looked up
  with OpenStreetMap's Nominatim geocoder, near the robot's home city.

The base URLs are in ``configs/qa_services.yaml``; each provider's base URL, timeout (3 s) and home city are also
settings (keyword arguments, e.g.
``RobotConfig(providers={"weather": {"url": "...", "timeout": 2}})``). Without the network the answer says so in
plain words ("I can't reach the weather service right now.", ``offline: true``). Responses are read up to 2 MB,
JSON or XML only.
"""

from __future__ import annotations

import base64
import datetime as dt
import json
import logging
import re
import threading
import urllib.error
import urllib.parse
import urllib.request
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from irobotics.apps.geo import City, Country, Gazetteer, default_gazetteer, distance_km
from irobotics.apps.qa_types import Answer, QAContext, Question

log = logging.getLogger(__name__)

SERVICES_CONFIG = "configs/qa_services.yaml"


def _services(path: str = SERVICES_CONFIG) -> dict[str, Any]:
    """The services' default base URLs (``configs/qa_services.yaml``); a ``ConfigError`` names a missing entry."""
    import yaml

    from irobotics.checkpoint import repo_path
    from irobotics.errors import ConfigError

    try:
        doc = yaml.safe_load(repo_path(path).read_text(encoding="utf-8"))
        return {"user_agent": str(doc["user_agent"]), "weather": str(doc["weather"]["url"]),
                "news": {str(k): str(v) for k, v in doc["news"].items()}, "map": str(doc["map"]["url"]),
                "geocoder": str(doc["map"]["geocoder"])}
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError) as exc:
        raise ConfigError(f"{path}: cannot read the QA services' URLs ({type(exc).__name__}: {exc})") from None


_SERVICES = _services()
USER_AGENT = _SERVICES["user_agent"]
MAX_BYTES = 2_000_000
DEFAULT_TIMEOUT = 3.0
DEFAULT_HOME = "Taipei"  # the paper's robot (National Taiwan University)
OPEN_METEO = _SERVICES["weather"]
NEWS_FEEDS = _SERVICES["news"]
TOPIC_WORDS = {"tech": "technology", "technology": "technology", "computer": "technology", "computers": "technology", "ai": "technology",
               "science": "science", "environment": "science", "climate": "science", "space": "science", "business": "business",
               "economy": "business", "market": "business", "markets": "business", "money": "business", "finance": "business",
               "health": "health", "medicine": "health", "medical": "health", "entertainment": "entertainment", "arts": "entertainment",
               "art": "entertainment", "movies": "entertainment", "film": "entertainment", "music": "entertainment",
               "sport": "sport", "sports": "sport", "football": "sport", "soccer": "sport", "tennis": "sport", "world": "world"}
OSM = _SERVICES["map"]
NOMINATIM = _SERVICES["geocoder"]
# WMO weather interpretation codes (Open-Meteo's "weather_code")
WMO = {0: "clear sky", 1: "mainly clear", 2: "partly cloudy", 3: "overcast", 45: "fog", 48: "freezing fog", 51: "light drizzle",
       53: "drizzle", 55: "heavy drizzle", 56: "freezing drizzle", 57: "heavy freezing drizzle", 61: "light rain", 63: "rain",
       65: "heavy rain", 66: "freezing rain", 67: "heavy freezing rain", 71: "light snow", 73: "snow", 75: "heavy snow",
       77: "snow grains", 80: "light showers", 81: "showers", 82: "violent showers", 85: "snow showers", 86: "heavy snow showers",
       95: "thunderstorms", 96: "thunderstorms with hail", 99: "thunderstorms with heavy hail"}
WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")


class ServiceError(Exception):
    """A web service could not be reached or gave an answer that is not one."""


def fetch(url: str, params: dict[str, Any] | None = None, timeout: float = DEFAULT_TIMEOUT) -> bytes:
    """GET ``url`` (with ``params`` as its query), at most :data:`MAX_BYTES`; a :class:`ServiceError` on any failure."""
    if params:
        url = url + ("&" if "?" in url else "?") + urllib.parse.urlencode(params, safe=",:")
    if not url.startswith(("http://", "https://")):
        raise ServiceError(f"not an http(s) URL: {url[:80]!r}")
    req = urllib.request.Request(url, headers={"User-Agent": USER_AGENT, "Accept": "application/json, application/xml, text/xml, */*"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:  # noqa: S310 - the URL's scheme is checked above
            body = r.read(MAX_BYTES + 1)
    except urllib.error.HTTPError as exc:
        raise ServiceError(f"HTTP {exc.code} from {url[:120]}") from exc
    except (urllib.error.URLError, OSError, ValueError) as exc:  # no network, DNS, refused, timeout
        raise ServiceError(f"{url[:120]}: {getattr(exc, 'reason', exc)}") from exc
    if len(body) > MAX_BYTES:
        raise ServiceError(f"{url[:120]}: answer over {MAX_BYTES} bytes")
    return body


def fetch_json(url: str, params: dict[str, Any] | None = None, timeout: float = DEFAULT_TIMEOUT) -> Any:
    try:
        return json.loads(fetch(url, params, timeout).decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ServiceError(f"{url[:120]}: not JSON ({exc})") from exc


def unreachable(service: str) -> str:
    return f"I can't reach the {service} right now."


def _place(question, geo: Gazetteer | None, home: str) -> tuple[Country | City | None, str | None, bool]:
    """(place, the name asked for, whether it is the home city): the question's first place the gazetteer knows."""
    names = [t for t, lab in question.analysis.entities if lab == "GPE"]
    for name in names:
        p = geo.place(name) if geo is not None else None
        if p is not None:
            return p, name, False
    if names:
        return None, names[0], False
    p = geo.place(home) if geo is not None else None
    return p, home, True


def _deg(v: float, pos: str, neg: str) -> str:
    return f"{abs(v):.2f}\u00b0 {pos if v >= 0 else neg}"


# -- weather --------------------------------------------------------------------------------------------------------
class WeatherProvider:
    """Weather now and for the coming days from Open-Meteo (``url``: its forecast endpoint)."""

    name = "Open-Meteo"

    def __init__(self, url: str = OPEN_METEO, timeout: float = DEFAULT_TIMEOUT, home: str = DEFAULT_HOME, geo: Gazetteer | None = None):
        self.url, self.timeout, self.home = url, float(timeout), home
        self._geo = geo

    @property
    def geo(self) -> Gazetteer | None:
        return self._geo or default_gazetteer()

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        geo = self.geo
        place, asked, _ = _place(q, geo, self.home)
        if place is None:
            return Answer(f"I don't know where {asked.title()} is, so I can't tell its weather." if asked else
                          "Which city do you mean?", q.category, data={"place": asked})
        label = geo.label(place)
        lat, lon = geo.location(place)
        params = {"latitude": f"{lat:.4f}", "longitude": f"{lon:.4f}", "timezone": "auto", "forecast_days": 7,
                  "current": "temperature_2m,relative_humidity_2m,weather_code,wind_speed_10m",
                  "daily": "weather_code,temperature_2m_max,temperature_2m_min,precipitation_probability_max"}
        try:
            data = fetch_json(self.url, params, self.timeout)
            text, detail = self.describe(data, label, q.analysis.tokens)
        except (ServiceError, KeyError, IndexError, TypeError, ValueError) as exc:
            log.info("weather: %s", exc)
            return Answer(unreachable("weather service"), q.category, offline=True, data={"place": label, "error": str(exc)})
        return Answer(text, q.category, data={"place": label, "lat": lat, "lon": lon, "source": self.name, **detail})

    def describe(self, data: dict, label: str, tokens: list[str]) -> tuple[str, dict]:
        daily = data["daily"]
        days = [dt.date.fromisoformat(d) for d in daily["time"]]
        words = set(tokens)
        i = 0
        if "tomorrow" in words:
            i = 1
        elif words & set(WEEKDAYS) or "weekend" in words:
            want = WEEKDAYS.index(next(w for w in tokens if w in WEEKDAYS)) if words & set(WEEKDAYS) else 5
            i = next((k for k, d in enumerate(days) if d.weekday() == want), 0)
        lo, hi = daily["temperature_2m_min"][i], daily["temperature_2m_max"][i]
        rain = (daily.get("precipitation_probability_max") or [None] * len(days))[i]
        sky = WMO.get(int(daily["weather_code"][i]), "mixed weather")
        rain_s = f", {int(rain)} % chance of rain" if rain is not None else ""
        detail = {"date": days[i].isoformat(), "min_c": lo, "max_c": hi, "rain_probability": rain, "sky": sky}
        if i == 0 and data.get("current"):
            cur = data["current"]
            now_sky = WMO.get(int(cur["weather_code"]), "mixed weather")
            detail.update(temperature_c=cur["temperature_2m"], now_sky=now_sky, wind_kmh=cur.get("wind_speed_10m"))
            wind = f", wind {cur['wind_speed_10m']:.0f} km/h" if cur.get("wind_speed_10m") is not None else ""
            return (f"In {label} it is {cur['temperature_2m']:.0f} \u00b0C now, {now_sky}{wind}; today {lo:.0f} to {hi:.0f} \u00b0C"
                    f"{rain_s} ({self.name}).", detail)
        when = "Tomorrow" if i == 1 else f"On {days[i].strftime('%A')}"
        return f"{when} in {label}: {sky}, {lo:.0f} to {hi:.0f} \u00b0C{rain_s} ({self.name}).", detail


# -- news ----------------------------------------------------------------------------------------------------------
def parse_feed(body: bytes) -> tuple[str | None, list[dict]]:
    """(the feed's title, its items ``{"title", "link", "published"}``) of an RSS 2.0 or Atom document."""
    try:
        root = ET.fromstring(body)
    except ET.ParseError as exc:
        raise ServiceError(f"not an RSS or Atom feed: {exc}") from exc
    atom = "{http://www.w3.org/2005/Atom}"
    items = []
    if root.tag == "rss" or root.find("channel") is not None:
        ch = root.find("channel")
        title = (ch.findtext("title") or "").strip() if ch is not None else None
        for it in (ch.findall("item") if ch is not None else []):
            items.append({"title": (it.findtext("title") or "").strip(), "link": (it.findtext("link") or "").strip(),
                          "published": (it.findtext("pubDate") or "").strip(), "summary": (it.findtext("description") or "").strip()})
    elif root.tag == f"{atom}feed":
        title = (root.findtext(f"{atom}title") or "").strip()
        for e in root.findall(f"{atom}entry"):
            link = e.find(f"{atom}link")
            items.append({"title": (e.findtext(f"{atom}title") or "").strip(), "link": link.get("href", "") if link is not None else "",
                          "published": (e.findtext(f"{atom}updated") or "").strip(), "summary": (e.findtext(f"{atom}summary") or "").strip()})
    else:
        raise ServiceError(f"not an RSS or Atom feed (root element {root.tag!r})")
    return title or None, [i for i in items if i["title"]]


class NewsProvider:
    """Headlines from an RSS feed (``url``: the general feed; ``feeds``: a feed per topic word)."""

    def __init__(self, url: str = NEWS_FEEDS["world"], timeout: float = DEFAULT_TIMEOUT, feeds: dict[str, str] | None = None,
                 headlines: int = 3):
        self.url, self.timeout, self.headlines = url, float(timeout), int(headlines)
        self.feeds = dict(NEWS_FEEDS if feeds is None else feeds)
        self.feeds.setdefault("world", url)

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        topic = next((TOPIC_WORDS[w] for w in q.analysis.tokens if w in TOPIC_WORDS and TOPIC_WORDS[w] in self.feeds), None)
        url = self.feeds.get(topic) if topic else self.url
        try:
            title, items = parse_feed(fetch(url, timeout=self.timeout))
        except ServiceError as exc:
            log.info("news: %s", exc)
            return Answer(unreachable("news service"), q.category, offline=True, data={"topic": topic, "error": str(exc)})
        if not items:
            return Answer("The news feed has no headlines right now.", q.category, data={"topic": topic, "headlines": []})
        want = [w for w in q.analysis.keywords if w not in TOPIC_WORDS and len(w) > 2 and w not in ("today", "latest", "new", "top")]
        first = [i for i in items if any(re.search(rf"\b{re.escape(w)}\b", i["title"] + " " + i["summary"], re.I) for w in want)]
        picked = (first + [i for i in items if i not in first])[: self.headlines]
        source = title or "the news feed"
        about = f" about {', '.join(w.title() for w in want)}" if want and first else ""
        lines = " ".join(f"{k + 1}. {i['title'].rstrip('.')}." for k, i in enumerate(picked))
        return Answer(f"Headlines{about} ({source}, RSS): {lines}", q.category,
                      data={"topic": topic, "feed": url, "source": source, "headlines": picked})


# -- maps -----------------------------------------------------------------------------------------------------------
def osm_link(lat: float, lon: float, zoom: int = 12, base: str = OSM) -> str:
    return f"{base.rstrip('/')}/?mlat={lat:.5f}&mlon={lon:.5f}#map={zoom}/{lat:.5f}/{lon:.5f}"


def osm_directions(a: tuple[float, float], b: tuple[float, float], base: str = OSM) -> str:
    route = urllib.parse.quote(f"{a[0]:.5f},{a[1]:.5f};{b[0]:.5f},{b[1]:.5f}")
    return f"{base.rstrip('/')}/directions?engine=fossgis_osrm_car&route={route}"


class LocatorMap:
    """An equirectangular world map of the country borders, drawn once; :meth:`png` adds a highlight and a dot."""

    def __init__(self, geo: Gazetteer, width: int = 512):
        import cv2

        self.cv2, self.geo, self.w, self.h = cv2, geo, int(width), int(width) // 2
        img = np.full((self.h, self.w, 3), (235, 215, 190), np.uint8)  # sea (BGR)
        for lon in range(-180, 181, 30):
            x = int(self.x(lon))
            cv2.line(img, (x, 0), (x, self.h - 1), (225, 200, 170), 1)
        for lat in range(-90, 91, 30):
            y = int(self.y(lat))
            cv2.line(img, (0, y), (self.w - 1, y), (225, 200, 170), 1)
        for polys in geo.borders.values():
            for poly in polys:
                pts = self.points(poly)
                cv2.fillPoly(img, [pts], (205, 225, 215), lineType=cv2.LINE_AA)
                cv2.polylines(img, [pts], True, (120, 130, 125), 1, lineType=cv2.LINE_AA)
        self.base = img

    def x(self, lon: float) -> float:
        return (lon + 180.0) / 360.0 * (self.w - 1)

    def y(self, lat: float) -> float:
        return (90.0 - lat) / 180.0 * (self.h - 1)

    def points(self, poly) -> np.ndarray:
        return np.array([[self.x(lon), self.y(lat)] for lon, lat in poly], np.float64).round().astype(np.int32)

    def png(self, lat: float, lon: float, country: str | None = None, to: tuple[float, float] | None = None) -> bytes:
        cv2 = self.cv2
        img = self.base.copy()
        for poly in self.geo.borders.get(country or "", []):
            pts = self.points(poly)
            cv2.fillPoly(img, [pts], (120, 200, 250), lineType=cv2.LINE_AA)
            cv2.polylines(img, [pts], True, (40, 90, 140), 1, lineType=cv2.LINE_AA)
        p = (int(round(self.x(lon))), int(round(self.y(lat))))
        if to is not None:
            q = (int(round(self.x(to[1]))), int(round(self.y(to[0]))))
            cv2.line(img, p, q, (40, 40, 200), 2, lineType=cv2.LINE_AA)
            cv2.circle(img, q, 5, (255, 255, 255), -1, lineType=cv2.LINE_AA)
            cv2.circle(img, q, 3, (40, 40, 220), -1, lineType=cv2.LINE_AA)
        cv2.circle(img, p, 6, (255, 255, 255), -1, lineType=cv2.LINE_AA)
        cv2.circle(img, p, 4, (30, 30, 230), -1, lineType=cv2.LINE_AA)
        ok, buf = cv2.imencode(".png", img)
        if not ok:
            raise RuntimeError("locator map: PNG encoding failed")
        return buf.tobytes()


_MAPS: dict[int, LocatorMap] = {}
_MAPS_LOCK = threading.Lock()


def locator_map(geo: Gazetteer) -> LocatorMap:
    with _MAPS_LOCK:
        if id(geo) not in _MAPS:
            _MAPS[id(geo)] = LocatorMap(geo)
        return _MAPS[id(geo)]


def data_url(png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


class MapProvider:
    """Where a place is (OpenStreetMap link and a locator map), the way between two places, and places the city data
    lacks through the Nominatim geocoder (``geocoder``; ``url``: the map site)."""

    name = "OpenStreetMap"

    def __init__(self, url: str = OSM, geocoder: str = NOMINATIM, timeout: float = DEFAULT_TIMEOUT, home: str = DEFAULT_HOME,
                 zoom: int = 12, geo: Gazetteer | None = None):
        self.url, self.geocoder, self.timeout, self.home, self.zoom = url, geocoder, float(timeout), home, int(zoom)
        self._geo = geo

    @property
    def geo(self) -> Gazetteer | None:
        return self._geo or default_gazetteer()

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        geo = self.geo
        places = []
        for name, lab in q.analysis.entities:
            if lab == "GPE" and geo is not None and geo.place(name) is not None:
                places.append(geo.place(name))
        if len(places) >= 2 or (len(places) == 1 and re.search(r"\b(?:from|between|distance|far)\b", q.text.lower()) and
                                len([n for n, lab in q.analysis.entities if lab == "GPE"]) >= 2):
            return self.route(q, places[0], places[1] if len(places) > 1 else None)
        if places:
            place = places[0]
            lat, lon = geo.location(place)
            ctry = geo.country_of(place)
            label = geo.label(place)
            link = osm_link(lat, lon, self.zoom if isinstance(place, City) else 5, self.url)
            where = f"{label} is in {ctry.continent}, at {_deg(lat, 'N', 'S')}, {_deg(lon, 'E', 'W')}" if ctry else \
                f"{label} is at {_deg(lat, 'N', 'S')}, {_deg(lon, 'E', 'W')}"
            data = {"place": label, "lat": lat, "lon": lon, "link": link, "source": "GeoNames"}
            data.update(self._image(lat, lon, ctry.code if ctry else None))
            return Answer(f"{where} (GeoNames). Map: {link}", q.category, data=data)
        what = self._what(q)
        if not what:
            return Answer("Which place should I show you on the map?", q.category, data={})
        return self.search(q, what)

    def _image(self, lat: float, lon: float, country: str | None, to: tuple[float, float] | None = None) -> dict:
        try:
            return {"image": data_url(locator_map(self.geo).png(lat, lon, country, to))}
        except Exception as exc:  # noqa: BLE001 - the link is the answer; the picture is extra
            log.warning("locator map: %s", exc)
            return {}

    def route(self, q, a: Country | City, b: Country | City | None):
        geo = self.geo
        if b is None:
            b, a = a, geo.place(self.home)
        pa, pb = geo.location(a), geo.location(b)
        km = distance_km(*pa, *pb)
        link = osm_directions(pa, pb, self.url)
        la, lb = geo.label(a), geo.label(b)
        data = {"from": la, "to": lb, "km": km, "link": link, "source": "GeoNames"}
        ctry = geo.country_of(a)
        data.update(self._image(*pa, ctry.code if ctry else None, pb))
        return Answer(f"{lb} is about {km:,.0f} km from {la} as the crow flies (GeoNames). Directions: {link}", q.category, data=data)

    @staticmethod
    def _what(q) -> str:
        """The place to look up, from the words after "to", "is", "find" ("how do I get to the train station")."""
        low = " ".join(q.analysis.tokens)
        m = re.search(r"\b(?:get to|go to|way to|directions to|route to|take me to|drive to|walk to|find|where is|where are|locate|"
                      r"show me|map of|nearest|closest)\b (?:the |a |an |me )?(?:nearest |closest )?(?P<x>[a-z0-9' ]+)$", low)
        if m:
            return m.group("x").strip()
        return " ".join(w for w in q.analysis.keywords if w not in ("map", "maps", "directions", "way", "route"))

    def search(self, q, what: str):
        query = f"{what}, {self.home}"
        try:
            hits = fetch_json(self.geocoder, {"q": query, "format": "jsonv2", "limit": 1}, self.timeout)
            hit = hits[0] if isinstance(hits, list) and hits else None
            if hit is not None:
                lat, lon, name = float(hit["lat"]), float(hit["lon"]), str(hit.get("display_name") or what)
        except (ServiceError, KeyError, TypeError, ValueError) as exc:
            log.info("map: %s", exc)
            return Answer(unreachable("map service"), q.category, offline=True, data={"query": query, "error": str(exc)})
        if hit is None:
            return Answer(f"I could not find {what} on the map near {self.home}.", q.category, data={"query": query})
        link = osm_link(lat, lon, 16, self.url)
        short = ", ".join(name.split(", ")[:3])
        data = {"place": name, "lat": lat, "lon": lon, "link": link, "query": query, "source": self.name}
        home = self.geo.place(self.home) if self.geo is not None else None
        if home is not None:
            hl = self.geo.location(home)
            data["km_from_home"] = distance_km(*hl, lat, lon)
            data.update(self._image(lat, lon, self.geo.country_of(home).code if self.geo.country_of(home) else None))
        return Answer(f"{short} ({self.name}). Map: {link}", q.category, data=data)
