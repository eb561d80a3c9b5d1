"""The QA bot's eight functions on real data (irobotics.apps.qa, facts, geo, wordnet, services, qa_eval; Wu et al.
2019, Section III-C): GeoNames and WordNet facts, the persona, time zones, the web functions against a local HTTP
server replaying hand-written recorded answers (tests/fixtures/qa), offline answers, configuration, and the
held-out dev files of data/qa_eval."""

from __future__ import annotations

import datetime as dt
import http.server
import json
import math
import threading
import time
import urllib.parse
from pathlib import Path

import numpy as np
import pytest

import irobotics
from irobotics.agents.dialogue_intent.keywords import is_factual, keyword_category
from irobotics.apps import qa_eval
from irobotics.apps.facts import Facts, load_persona, normalise, utc_offset
from irobotics.apps.geo import City, Country, default_gazetteer, distance_km, norm
from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.qa import FUNCTIONS, QABot, QAContext, build_provider
from irobotics.apps.robot import RobotConfig
from irobotics.apps.services import MapProvider, NewsProvider, ServiceError, WeatherProvider, fetch, parse_feed
from irobotics.apps.wordnet import DEFAULT_ROOT, WordNet
from irobotics.errors import ConfigError, DataError

ROOT = Path(__file__).resolve().parent.parent
FIX = Path(__file__).resolve().parent / "fixtures" / "qa"
FIXED = dt.datetime(2019, 6, 3, 14, 5, tzinfo=dt.timezone.utc)  # a Monday

pytestmark = pytest.mark.skipif(not (Path(DEFAULT_ROOT) / "index.noun").is_file(),
                                reason="needs WordNet 3.0 under /usr/share/wordnet (Debian's wordnet-base: make system-deps)")


@pytest.fixture(scope="module")
def geo():
    return default_gazetteer()


@pytest.fixture(scope="module")
def wn():
    return WordNet()


@pytest.fixture(scope="module")
def kb():
    return KnowledgeBase.load()


@pytest.fixture(scope="module")
def facts(geo, wn, kb):
    return Facts(geo, wn, load_persona(FIX / "persona.yaml"), kb)


@pytest.fixture(scope="module")
def classifier():
    return irobotics.load_checkpoint(ROOT / "checkpoints/dialogue_intent")


@pytest.fixture(scope="module")
def bot(kb, classifier, facts):
    return QABot(kb, classifier, facts=facts)


def ctx(**kw):
    return QAContext(now=lambda: FIXED, **kw)


# -- a local HTTP server replaying the recorded answers ------------------------------------------------------------
class Replay(http.server.BaseHTTPRequestHandler):
    routes = {"/v1/forecast": ("open_meteo_forecast.json", "application/json"), "/news/world.rss": ("bbc_world.rss", "application/rss+xml"),
              "/news/health.rss": ("bbc_health.rss", "application/rss+xml"), "/atom.xml": ("atom_feed.xml", "application/atom+xml"),
              "/search": ("nominatim_search.json", "application/json")}
    seen: list = []

    def do_GET(self):  # noqa: N802 - http.server's name
        url = urllib.parse.urlsplit(self.path)
        type(self).seen.append((url.path, dict(urllib.parse.parse_qsl(url.query)), self.headers.get("User-Agent")))
        if url.path == "/slow":
            time.sleep(1.5)
        if url.path in self.routes:
            name, ctype = self.routes[url.path]
            body, status = (FIX / name).read_bytes(), 200
        elif url.path == "/empty":
            body, status, ctype = b"[]", 200, "application/json"
        elif url.path == "/garbage":
            body, status, ctype = b"<html>oops", 200, "text/html"
        else:
            body, status, ctype = b"not found", 404, "text/plain"
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        try:
            self.wfile.write(body)
        except BrokenPipeError:  # the client gave up (the timeout test)
            pass

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def service():
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Replay)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{srv.server_address[1]}"
    srv.shutdown()
    srv.server_close()


@pytest.fixture
def dead_url():
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}"


# -- WordNet ---------------------------------------------------------------------------------------------------
def test_wordnet_reads_senses_base_forms_and_pointers(wn):
    robot = wn.synsets("robot")[0]
    assert robot.definition == "a mechanism that can move automatically" and robot.pos == "n" and "robot" in robot.lemmas
    assert [h.name for h in wn.hypernyms(robot)] == ["mechanism"] and "android" in [h.name for h in wn.hyponyms(robot)]
    assert wn.morphy("geese", "n") == ["goose"] and "run" in wn.morphy("ran", "v") and wn.morphy("happier", "a") == ["happy"]
    assert wn.synsets("ran", "v")[0].definition.startswith("move fast by using one's feet")
    assert wn.synsets("ice cream")[0].definition.startswith("frozen dessert")
    assert wn.synsets("qwzxv") == []
    # a named instance (a city) is no common word; an adjective or a plain noun is
    assert not wn.is_common_word("nairobi") and wn.is_common_word("nice") and wn.is_common_word("bath")
    with pytest.raises(DataError, match="no database"):
        WordNet("/nonexistent")


# -- the gazetteer --------------------------------------------------------------------------------------------------
def test_gazetteer_resolves_names_aliases_and_cities(geo):
    assert geo.country("Kenya").capital == "Nairobi" and geo.country("KE").name == "Kenya"
    assert geo.country("the UK").code == "GB" and geo.country("USA").code == "US" and geo.country("Czech Republic").code == "CZ"
    sp = geo.place("São Paulo")
    assert isinstance(sp, City) and sp.country_code == "BR" and sp.timezone == "America/Sao_Paulo"
    assert geo.place("Peking").name == "Beijing" and geo.place("new york").country_code == "US"
    assert geo.place("Paris").country_code == "FR"  # the most populous Paris
    assert geo.place("tokyo japan").name == "Tokyo" and geo.place("London, Canada").country_code == "CA"
    assert isinstance(geo.place("Mexico"), Country)  # a country before its capital's name
    assert geo.capital_city(geo.country("KE")).name == "Nairobi" and geo.capital_of(geo.place("Nairobi")).code == "KE"
    assert geo.timezone(geo.country("US")) == "America/New_York" and geo.timezone(geo.place("Nairobi")) == "Africa/Nairobi"
    assert geo.place("Zzyzxland") is None and geo.place("") is None
    assert norm("Côte d'Ivoire") == "cote d ivoire" and norm("The Gambia") == "gambia"


def test_gazetteer_finds_places_in_text_but_not_common_words(geo, wn):
    from irobotics.apps import nlp

    def spans(text):
        return [s for _, _, s in geo.match(nlp.tokenize(text), nlp.capitalised(text), wn.is_common_word)]

    assert spans("what time is it in new york or nairobi") == ["new york", "nairobi"]
    assert spans("the weather is nice today") == []  # "nice" the adjective
    assert spans("I flew from Nice to Reading") == ["nice", "reading"]  # capitalised inside the sentence: the cities
    assert spans("weather in paris") == ["paris"]  # a city of a million people or more
    assert spans("what time is it in the US") == ["us"] and spans("tell us a story") == []


def test_distance_is_the_haversine_great_circle():
    assert distance_km(0, 0, 0, 90) == pytest.approx(math.pi / 2 * 6371.0)
    assert distance_km(10, 20, 10, 20) == 0.0
    # Taipei - Tokyo: about 2,100 km
    assert distance_km(25.05306, 121.52639, 35.6895, 139.69171) == pytest.approx(2100, abs=30)


# -- facts ------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("question,expect", [
    ("What is the capital of Kenya?", "Nairobi is the capital of Kenya (GeoNames)."),
    ("what's the capital of the UK", "London is the capital of the United Kingdom (GeoNames)."),
    ("Nairobi is the capital of which country?", "Nairobi is the capital of Kenya (GeoNames)."),
    ("Which city is Uruguay's capital?", "Montevideo is the capital of Uruguay (GeoNames)."),
    ("Which continent is Peru in?", "Peru is in South America"),
    ("Which country is Timbuktu in?", "Timbuktu is a city in Mali, in Africa (GeoNames)."),
    ("What currency do they use in Japan?", "The currency of Japan is the Yen (JPY) (GeoNames)."),
    ("What language is spoken in Brazil?", "The main language of Brazil is Portuguese"),
    ("Which countries border Kenya?", "Kenya borders Ethiopia, Tanzania, South Sudan, Somalia and Uganda (GeoNames)."),
    ("What time zone is Nairobi in?", "Nairobi, Kenya is in the Africa/Nairobi time zone (UTC+03:00) (GeoNames)."),
    ("What does ubiquitous mean?", "Ubiquitous means being present everywhere at once (WordNet)."),
    ("Define geese.", "Goose means web-footed long-necked typically gregarious migratory aquatic birds usually larger and less aquatic than "
                      "ducks. It can also mean a man who is a stupid incompetent fool (WordNet)."),
    ("How tall are you?", "I am about 60 cm tall (persona)."),
    ("What's your name?", "I am Iris, a small social research robot (persona)."),
    ("Where were you made?", "I was made by a university robotics lab (persona)."),
    ("Do you remember me?", "I remember what you say during one conversation (persona)."),
    ("tell me about reinforcement learning", "Reinforcement learning trains an agent by trial and error"),
])
def test_facts_answer_from_their_source(facts, question, expect):
    fact = facts.answer(question)
    assert fact is not None and fact.text.startswith(expect), fact and fact.text


def test_facts_numbers_match_the_data(facts, geo):
    fact = facts.answer("How many people live in Tokyo?")
    assert fact.data["population"] == geo.place("Tokyo").population and f"{geo.place('Tokyo').population:,}" in fact.text
    fact = facts.answer("how big is Russia")
    assert fact.relation == "area" and fact.data["area_km2"] == geo.country("RU").area_km2


def test_facts_say_nothing_they_do_not_hold(facts):
    assert facts.answer("what is a flux capacitor") is None
    assert facts.answer("what is the capital of Zzyzxland") is None
    assert facts.answer("") is None and facts.answer("???") is None
    assert Facts().answer("What is the capital of Kenya?") is None  # no sources at all


def test_normalise_drops_politeness_and_spells_contractions():
    assert normalise("Hey Iris, could you tell me what's the capital of Peru, please?") == "what is the capital of peru"
    assert normalise("Do you know who's there?") == "who is there"


def test_related_topics_of_a_country_a_city_a_word_and_an_article(facts, kb):
    f = facts.related("Kenya")
    assert f.source == "GeoNames" and f.data["capital"] == "Nairobi" and "Uganda" in f.data["neighbours"] and "Africa" in f.text
    f = facts.related("Nairobi")
    assert "its country Kenya" in f.text and len(f.data["nearby"]) == 3
    f = facts.related("robots")
    assert f.source == "the robot's knowledge base" and f.data["topics"] == kb.related("robot")
    f = facts.related("dog")
    assert f.source == "WordNet" and "canine" in f.data["broader"] and "puppy" in f.data["narrower"]
    assert facts.related("qwzxv") is None


# -- routing ------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text,category", [
    ("what time zone is london in", "information_retrieval"), ("what does forecast mean", "information_retrieval"),
    ("how many people live in germany", "information_retrieval"), ("where were you made", "information_retrieval"),
    ("what time is it in rome", "time"), ("where is peru", None), ("show me the capital of peru on a map", "map"),
    ("what is the weather in the capital of japan", "weather")])
def test_factual_frames_route_to_information_retrieval(text, category):
    assert keyword_category(text) == category
    assert is_factual(text) == (category == "information_retrieval")


# -- the QA bot's functions --------------------------------------------------------------------------------------------
def test_time_here_and_in_a_named_place(bot):
    assert bot.answer("what time is it?", ctx())[1].text == "It is 2:05 PM on Monday, 3 June 2019."
    q, a = bot.answer("what time is it in Tokyo?", ctx())
    assert q.category == "time" and a.text == "It is 11:05 PM in Tokyo (Asia/Tokyo, UTC+09:00) on Monday, 3 June 2019."
    assert bot.answer("what time is it in nairobi", ctx())[1].text.startswith("It is 5:05 PM in Nairobi (Africa/Nairobi, UTC+03:00)")
    a = bot.answer("what is the time in Brazil", ctx())[1]  # a country: its capital's zone
    assert a.data["timezone"] == "America/Sao_Paulo" and "in Brazil (in Brasilia)" in a.text and a.text.startswith("It is 11:05 AM")
    assert bot.answer("what day is it in Sydney", ctx())[1].text.endswith("on Tuesday, 4 June 2019.")


def test_utc_offset_follows_daylight_saving():
    assert utc_offset("Europe/London", dt.datetime(2019, 1, 15, tzinfo=dt.timezone.utc)) == "UTC+00:00"
    assert utc_offset("Europe/London", FIXED) == "UTC+01:00" and utc_offset("America/St_Johns", FIXED) == "UTC-02:30"
    assert utc_offset("No/Such_Zone") == "UTC"


def test_retrieval_remembers_the_topic_for_related_topics(bot):
    c = ctx()
    _, a = bot.answer("what is the capital of Kenya?", c)
    assert a.data["source"] == "GeoNames" and c.last_topic == "Kenya"
    q, a = bot.answer("any related topics?", c)
    assert q.category == "related_topics" and a.data["topic"] == "Kenya" and "Nairobi" in a.text
    _, a = bot.answer("what is a flux capacitor", c)
    assert a.text.startswith("I don't know about flux capacitor yet.")
    q, a = bot.answer("Related to what?", QAContext())
    assert a.text.startswith("Related to what? Ask me about a topic first")


def test_bad_input_is_answered_in_one_line(bot):
    for text in ["", "?!?!", "x" * 5000, "\u2603\u2603 \u00fc\u00f1\u00ee\u00e7\u00f8d\u00e9", "what is the capital of",
                 "<script>alert(1)</script>", "population of"]:
        q, a = bot.answer(text, ctx())
        assert isinstance(a.text, str) and a.text and "\n" not in a.text and q.category in FUNCTIONS


def test_a_failing_provider_is_one_line_not_a_crash(kb, facts):
    class Broken:
        def answer(self, q, c):
            raise RuntimeError("boom")

    q, a = QABot(kb, providers={"weather": Broken()}, facts=facts).answer("will it rain in Dublin?", ctx())
    assert q.category == "weather" and a.text == "Sorry, I could not answer that (weather failed)." and a.data["error"]


# -- web functions, replayed ---------------------------------------------------------------------------------------------
def test_weather_from_open_meteo(bot, geo, service):
    w = WeatherProvider(url=service + "/v1/forecast", geo=geo)
    b = QABot(bot.kb, bot.classifier, providers={"weather": w}, facts=bot.facts)
    Replay.seen.clear()
    q, a = b.answer("what's the weather in Dublin?", ctx())
    assert q.category == "weather" and not a.offline
    assert a.text == "In Dublin, Ireland it is 15 \u00b0C now, overcast, wind 18 km/h; today 9 to 16 \u00b0C, 20 % chance of rain (Open-Meteo)."
    path, query, agent = Replay.seen[-1]
    dublin = geo.place("Dublin")
    assert path == "/v1/forecast" and float(query["latitude"]) == pytest.approx(dublin.lat, abs=1e-3)
    assert float(query["longitude"]) == pytest.approx(dublin.lon, abs=1e-3) and "temperature_2m" in query["current"] and "irobotics" in agent
    a = b.answer("will it rain in Dublin tomorrow?", ctx())[1]
    assert a.text == "Tomorrow in Dublin, Ireland: light rain, 8 to 14 \u00b0C, 85 % chance of rain (Open-Meteo)."
    assert b.answer("weather in Dublin on saturday", ctx())[1].text.startswith("On Saturday in Dublin, Ireland: rain, 9 to 14")
    a = b.answer("is it going to rain?", ctx())[1]  # no place: the robot's home city
    assert a.data["place"] == "Taipei, Taiwan" and float(Replay.seen[-1][1]["latitude"]) == pytest.approx(25.05306, abs=1e-3)


def test_news_from_rss_and_atom(bot, service):
    feeds = {"world": service + "/news/world.rss", "health": service + "/news/health.rss"}
    n = NewsProvider(url=feeds["world"], feeds=feeds)
    b = QABot(bot.kb, bot.classifier, providers={"news": n}, facts=bot.facts)
    a = b.answer("what's the news today?", ctx())[1]
    assert a.text == ("Headlines (BBC News, RSS): 1. Leaders meet for climate summit in Geneva. 2. Floods close roads across Kenya. "
                      "3. New bridge opens in Lisbon.") and len(a.data["headlines"]) == 3
    a = b.answer("any news about kenya?", ctx())[1]
    assert a.text.startswith("Headlines about Kenya (BBC News, RSS): 1. Floods close roads across Kenya.")
    a = b.answer("give me the latest health news", ctx())[1]
    assert a.data["topic"] == "health" and "Hospitals trial robot helpers" in a.text
    title, items = parse_feed((FIX / "atom_feed.xml").read_bytes())
    assert title == "Example Science Feed" and items[0]["title"] == "Telescope spots a young planet" and items[0]["link"].endswith("/1")
    with pytest.raises(ServiceError, match="not an RSS"):
        parse_feed(b"<html><body>hi</body></html>")


def test_map_link_locator_picture_and_route(bot, geo):
    import cv2

    q, a = bot.answer("show me Nairobi on a map", ctx())
    assert q.category == "map" and not a.offline
    assert a.text == ("Nairobi, Kenya is in Africa, at 1.28\u00b0 S, 36.82\u00b0 E (GeoNames). "
                      "Map: https://www.openstreetmap.org/?mlat=-1.28333&mlon=36.81667#map=12/-1.28333/36.81667")
    img = cv2.imdecode(np.frombuffer(__import__("base64").b64decode(a.data["image"].split(",", 1)[1]), np.uint8), cv2.IMREAD_COLOR)
    h, w = img.shape[:2]
    x, y = round((36.81667 + 180) / 360 * (w - 1)), round((90 + 1.28333) / 180 * (h - 1))
    b, g, r = img[y, x].astype(int)
    assert (w, h) == (512, 256) and r > 180 and g < 80 and b < 80  # the red dot on the place
    img = cv2.imdecode(np.frombuffer(__import__("base64").b64decode(bot.answer("show me Brazil on a map", ctx())[1].data["image"].split(",", 1)[1]),
                                     np.uint8), cv2.IMREAD_COLOR)
    amazon = img[round((90 + 5) / 180 * (h - 1)), round((180 - 62) / 360 * (w - 1))].astype(int)
    siberia = img[round((90 - 62) / 180 * (h - 1)), round((180 + 95) / 360 * (w - 1))].astype(int)
    pacific = img[round(90 / 180 * (h - 1)), round((180 - 150) / 360 * (w - 1))].astype(int)
    # the country highlighted, another country's land, the sea (BGR)
    assert tuple(amazon) == (120, 200, 250) and tuple(siberia) == (205, 225, 215) and tuple(pacific) == (235, 215, 190)
    q, a = bot.answer("how far is Tokyo from Taipei", ctx())
    assert q.category == "map" and a.data["km"] == pytest.approx(2100, abs=30) and "/directions?" in a.data["link"]
    assert a.text.startswith("Taipei, Taiwan is about 2,1")


def test_map_geocodes_other_places_with_nominatim(bot, geo, service):
    m = MapProvider(geocoder=service + "/search", geo=geo)
    b = QABot(bot.kb, bot.classifier, providers={"map": m}, facts=bot.facts)
    Replay.seen.clear()
    q, a = b.answer("how do I get to the train station?", ctx())
    assert q.category == "map" and not a.offline and Replay.seen[-1][1]["q"] == "train station, Taipei"
    assert a.text == ("Taipei Main Station, Zhongzheng District, Taipei (OpenStreetMap). "
                      "Map: https://www.openstreetmap.org/?mlat=25.04780&mlon=121.51700#map=16/25.04780/121.51700")
    assert a.data["km_from_home"] < 2
    m.geocoder = service + "/empty"
    assert b.answer("where is the nearest cafe", ctx())[1].text == "I could not find cafe on the map near Taipei."


@pytest.mark.parametrize("question,function,service_name", [
    ("what's the weather in Taipei", "weather", "weather service"), ("any news today?", "news", "news service"),
    ("directions to the museum", "map", "map service")])
def test_web_functions_without_their_service_say_so_plainly(bot, dead_url, question, function, service_name):
    provs = {"weather": {"url": dead_url + "/v1/forecast"}, "news": {"url": dead_url + "/rss.xml", "feeds": {}},
             "map": {"geocoder": dead_url + "/search"}}
    b = QABot(bot.kb, bot.classifier, providers=provs, facts=bot.facts)
    q, a = b.answer(question, ctx())
    assert q.category == function and a.offline and a.text == f"I can't reach the {service_name} right now."
    assert "--provider" not in a.text and "package.module" not in a.text


def test_a_slow_or_broken_service_is_offline_within_its_timeout(geo, service):
    w = WeatherProvider(url=service + "/slow", timeout=0.3, geo=geo)
    t0 = time.perf_counter()
    a = QABot(providers={"weather": w}).answer("weather in Dublin", ctx())[1]
    assert a.offline and time.perf_counter() - t0 < 1.2
    for path in ("/garbage", "/nothing-here"):
        a = QABot(providers={"weather": WeatherProvider(url=service + path, geo=geo)}).answer("weather in Dublin", ctx())[1]
        assert a.offline and a.text == "I can't reach the weather service right now."
    with pytest.raises(ServiceError, match="not an http"):
        fetch("file:///etc/passwd")


def test_providers_are_configured_by_options_or_replaced(service):
    cfg = RobotConfig(providers={"weather": {"url": service + "/v1/forecast", "timeout": 2}, "news": {"url": service + "/news/world.rss"}})
    b = QABot(providers=cfg.providers)
    assert isinstance(b.providers["weather"], WeatherProvider) and b.providers["weather"].timeout == 2.0
    assert b.providers["news"].url.endswith("/news/world.rss")
    assert not b.answer("what's the weather in Dublin?", ctx())[1].offline
    assert type(build_provider({"class": "irobotics.apps.services:NewsProvider", "headlines": 1}, "news")).__name__ == "NewsProvider"
    with pytest.raises(ConfigError, match="provider weather: bad options \\['colour'\\]"):
        QABot(providers={"weather": {"colour": "red"}})
    with pytest.raises(ConfigError, match="need a 'class'"):
        build_provider({"url": "x"}, "information_retrieval")
    with pytest.raises(ConfigError, match="robot.providers.weather"):
        RobotConfig(providers={"weather": 3})


# -- the held-out evaluation files ---------------------------------------------------------------------------------
def test_factual_scoring_rules():
    item = {"id": "x", "question": "?", "answers": ["Copenhagen"], "kind": "capital"}
    assert qa_eval.factual_correct(item, "COPENHAGEN is the capital") and not qa_eval.factual_correct(item, "Oslo")
    pop = {"id": "y", "question": "?", "answers": [], "kind": "population", "value": 1_000_000}
    assert qa_eval.numbers("about 1,340,000 people, or 1.3 million; 7 km") == [1_340_000, 1_300_000, 7]
    assert qa_eval.factual_correct(pop, "about 1,340,000 people") and not qa_eval.factual_correct(pop, "about 1,360,000 people")
    assert qa_eval.factual_correct(pop, "0.66 million") and not qa_eval.factual_correct(pop, "no figure")
    with pytest.raises(DataError, match="unknown file"):
        qa_eval.load_split("factual", "train")


def test_dev_files_factual_and_routing(bot):
    """The dev splits (tuned on; the test splits are measured by benchmarks/qa_factual.py and qa_routing.py)."""
    fact = qa_eval.factual_eval(bot, qa_eval.load_split("factual", "dev"), ctx)
    assert fact["n"] == 40 and fact["accuracy"] >= 0.9, [r for r in fact["items"] if not r["right"]]
    route = qa_eval.routing_eval(bot, qa_eval.load_split("routing", "dev"))
    assert route["n"] == 197 and route["accuracy"] >= 0.95, [r for r in route["items"] if not r["right"]]
    # without the sources the same bot fails them: the figure comes from the data, not from the scoring
    bare = QABot(bot.kb, bot.classifier, facts=Facts(articles=bot.kb))
    assert qa_eval.factual_eval(bare, qa_eval.load_split("factual", "dev"), ctx)["accuracy"] < 0.3


def test_eval_files_are_read_and_checked(tmp_path):
    f = tmp_path / "bad.jsonl"
    f.write_text(json.dumps({"id": "a", "text": "hi", "function": "time"}) + "\n{\"id\": \"b\"}\n")
    with pytest.raises(DataError, match="bad.jsonl:2: missing field"):
        qa_eval.read_jsonl(f, ("id", "text", "function"))


def test_persona_file_is_read_or_left_out_with_a_warning(tmp_path, caplog):
    robot = load_persona(FIX / "persona.yaml")
    assert robot["name"] == "Iris" and robot["facts"]["height"] == "about 60 cm"
    assert load_persona(tmp_path / "missing.yaml") is None
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [1, 2\n")
    assert load_persona(bad) is None
    bad.write_text("robot:\n  facts: [a, b]\n")
    assert load_persona(bad) is None and "no 'robot' mapping" in caplog.text
    assert Facts(persona=None).answer("how tall are you") is None  # without a persona: no made-up facts


def test_service_urls_come_from_the_config_file(tmp_path):
    import yaml

    from irobotics.apps import services
    from irobotics.errors import ConfigError

    doc = yaml.safe_load((ROOT / "configs/qa_services.yaml").read_text())
    assert services.OPEN_METEO == doc["weather"]["url"] and services.NOMINATIM == doc["map"]["geocoder"]
    assert services.WeatherProvider().url == doc["weather"]["url"] and services.NewsProvider().feeds == doc["news"]
    bad = tmp_path / "s.yaml"
    bad.write_text("weather: {url: http://x}\n")
    with pytest.raises(ConfigError, match="s.yaml: cannot read the QA services' URLs"):
        services._services(str(bad))
