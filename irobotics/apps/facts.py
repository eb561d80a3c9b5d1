"""The QA bot's knowledge: facts from real, installed data for the functions "information retrieval" and "related
topics" (Wu et al. 2019, Section III-C and Fig. 4).

Sources, each named in the answer it gives:

* **GeoNames** (:mod:`irobotics.apps.geo`): countries, capitals, cities, populations, continents, currencies,
  languages, neighbours, areas, time zones.
* **WordNet** 3.0 (:mod:`irobotics.apps.wordnet`): what words mean, and their broader and narrower words.
* **persona**: the robot's own facts (``data/persona/persona.yaml``: ``robot.name`` and ``robot.facts``; the robot
  is Iris).
* **the robot's knowledge base** (:class:`irobotics.apps.knowledge.KnowledgeBase`): the project's short articles
  on the paper's own concepts (drives, mood, the DQN, chit-chat, style transfer...), ranked by BM25.

:meth:`Facts.answer` reads the question as a relation and its subject ("the capital of X", "how many people live
in X", "what does X mean", "how tall are you") with patterns over the normalised text, then asks the source that
holds that relation; a question with no such pattern is looked up by its subject ("tell me about X", "what is X":
the robot itself, an article of the same title, a place, a word), and last by BM25 over the articles with the
keyword query. :meth:`Facts.related` gives the related topics of a subject (a country's capital, neighbours and
continent; a city's country and nearest cities; a word's broader and narrower words; an article's related ones).
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from irobotics.apps.geo import City, Country, Gazetteer, distance_km, the_name
from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.wordnet import Synset, WordNet
from irobotics.checkpoint import repo_path

log = logging.getLogger(__name__)

PERSONA_PATH = "data/persona/persona.yaml"
GEONAMES, WORDNET, PERSONA, ARTICLES = "GeoNames", "WordNet", "persona", "the robot's knowledge base"


@dataclass
class Fact:
    """An answer and where it came from; ``topic`` is what a follow-up "related topics" question is about."""

    text: str
    source: str
    topic: str | None = None
    relation: str | None = None
    data: dict[str, Any] = field(default_factory=dict)


# -- the question ---------------------------------------------------------------------------------------------------
_CONTRACTIONS = ((r"\bwhat's\b", "what is"), (r"\bwho's\b", "who is"), (r"\bwhere's\b", "where is"), (r"\bhow's\b", "how is"),
                 (r"\bwhat're\b", "what are"), (r"\bwhats\b", "what is"), (r"\bu\b", "you"), (r"\bur\b", "your"),
                 (r"\bcan't\b", "cannot"), (r"\bdon't\b", "do not"), (r"\bdoesn't\b", "does not"), (r"\bisn't\b", "is not"),
                 (r"\baren't\b", "are not"))
_POLITE = re.compile(
    r"^(?:(?:hey|hi|hello|ok|okay|so|well|iris|robot|please)[, ]+)*"
    r"(?:(?:can|could|would|will) you (?:please )?(?:tell me|say|let me know|look up|find out|check)(?: for me)?[, ]*"
    r"|(?:please )?(?:tell me|let me know|i (?:want|would like|'d like) to know|i wonder|i am curious|do you know|do you happen to know)[, ]*)?")
_TAIL = re.compile(r"(?:[, ]+(?:please|now|today|right now|for me|again|exactly|currently|at the moment|then))+$")


def normalise(text: str) -> str:
    """Lower case, contractions spelled out, curly quotes straightened, polite openings and end punctuation dropped."""
    s = text.lower().replace("\u2019", "'").replace("\u2018", "'").replace("`", "'")
    s = re.sub(r"[?!.;:\"]+", " ", s)
    for pat, rep in _CONTRACTIONS:
        s = re.sub(pat, rep, s)
    s = " ".join(s.split())
    s = _POLITE.sub("", s, count=1).strip(" ,")
    s = _TAIL.sub("", s).strip(" ,")
    return s


def clean_subject(x: str) -> str:
    x = re.sub(r"^(?:the (?:country|city|town|nation|state|word|term) of |the (?:country|city|town|nation|word|term) |"
               r"(?:a|an|the) |(?:country|city|town|word|term) (?:of )?)", "", x.strip(" ,'\""))
    x = re.sub(r"(?:'s|')$", "", x)
    x = re.sub(r"\s+(?:is|are|located|situated|exactly|right now|now|today|at the moment|these days|currently|nowadays)$", "", x)
    return x.strip(" ,'\"")


def _rx(*patterns: str) -> list[re.Pattern]:
    return [re.compile(p) for p in patterns]


WH = r"(?:which|what)"
GEO_PATTERNS: list[tuple[str, list[re.Pattern]]] = [
    ("capital_of_city", _rx(
        rf"^{WH} (?:country|nation)(?: is| has)? (?P<x>.+?) (?:as )?(?:its |the )?capital(?: city)?(?: of)?$",
        rf"^(?P<x>.+?) is (?:the )?capital(?: city)? of {WH} (?:country|nation)$",
        rf"^(?:of )?{WH} (?:country|nation) is (?P<x>.+?) the capital(?: city)?(?: of)?$",
        rf"^{WH} (?:country|nation)(?:'s| s) capital is (?P<x>.+)$",
        r"^(?P<x>.+?) is (?:the )?capital(?: city)? of what$")),
    ("capital", _rx(r"capital(?: city)? (?:of|in|for) (?P<x>.+)$", rf"^(?:{WH} is |name )?(?P<x>.+?)(?:'s| s) capital(?: city)?$",
                    rf"^{WH} is the capital(?: city)? (?:called )?in (?P<x>.+)$", r"^(?P<x>.+?) capital(?: city)?$")),
    ("population", _rx(
        r"population (?:of|in|for) (?P<x>.+)$", r"^(?P<x>.+?)(?:'s| s) population$",
        r"how many (?:people|inhabitants|residents|persons|humans|citizens|folks) (?:live|are living|reside|are there|are|dwell|living|does it have)"
        r" (?:in|at) (?P<x>.+)$",
        r"how many (?:people|inhabitants|residents|citizens) (?:does|do) (?P<x>.+?) have$",
        r"^how (?:populous|populated|many people is) (?:is )?(?P<x>.+)$",
        r"^how many people (?:are )?in (?P<x>.+)$", r"number of (?:people|inhabitants|residents) (?:in|of) (?P<x>.+)$")),
    ("continent", _rx(
        rf"^(?:in |on )?{WH} continent (?:is|are|does) (?P<x>.+?)(?: located| situated| found| lie| belong)?(?: in| on| part of| to)?$",
        rf"^(?P<x>.+?) is (?:in|on|located in|located on|part of) {WH} continent$", r"continent (?:of|for) (?P<x>.+)$")),
    ("country_of", _rx(
        rf"^(?:in |to )?{WH} country (?:is|does|are) (?P<x>.+?)(?: located| situated| found| lie| belong)?(?: in| part of| to)?$",
        rf"^(?P<x>.+?) is (?:in|located in|a city in|situated in|part of|a city of) {WH} country$",
        rf"^{WH} country (?:does|do) (?P<x>.+?) (?:belong to|lie in|sit in|lie)$", r"^(?:the )?country of (?P<x>.+)$",
        r"^where (?:is|are) (?P<x>.+?)(?: located| situated| found| on the map| in the world)?$",
        r"^(?:where|which country) (?:does|do) (?P<x>.+?) (?:lie|belong)(?: to)?$")),
    ("timezone", _rx(
        r"time ?zones? (?:of|in|for|at|used in|does) (?P<x>.+?)(?: use| have| in)?$",
        rf"^{WH} time ?zones? (?:is|are|does|do|has) (?P<x>.+?)(?: in| use| have| on| located in)?$",
        r"^(?P<x>.+?)(?:'s| s) time ?zone$", r"utc offset (?:of|in|for) (?P<x>.+)$")),
    ("currency", _rx(
        r"(?:currency|money) (?:of|in|used in|is used in|do they use in|for) (?P<x>.+)$",
        rf"^{WH} (?:currency|money) (?:is used|is|do they use|do people use|does|do) (?:in )?(?P<x>.+?)(?: use| have| pay with)?$",
        r"^(?P<x>.+?)(?:'s| s) currency$", r"^how do (?:people|you|they) pay in (?P<x>.+)$",
        r"^what do (?:people|you|they) pay with in (?P<x>.+)$")),
    ("language", _rx(
        r"(?:official )?languages? (?:is |are )?(?:spoken |used |official )?(?:in|of|for) (?P<x>.+)$",
        rf"^{WH} (?:official )?languages? (?:do|does|is|are) (?:they |people |the people |you )?(?:speak|spoken|use|talk)(?: in)? (?P<x>.+)$",
        rf"^{WH} (?:official )?languages? (?:do|does) (?P<x>.+?) speak$", r"^(?P<x>.+?)(?:'s| s) (?:official )?languages?$",
        r"^what do (?:they|people) speak in (?P<x>.+)$")),
    ("neighbours", _rx(
        rf"^{WH} (?:countries|nations|country) (?:border|borders|neighbou?r|neighbou?rs|are next to|is next to|are adjacent to|"
        r"surround|touch|share a border with)"
        r" (?P<x>.+)$",
        r"neighbou?r(?:s|ing countries|ing nations)? (?:of|to) (?P<x>.+)$", rf"^{WH} (?:countries|nations) (?:does|do) (?P<x>.+?) border(?: with)?$",
        r"^(?P<x>.+?)(?:'s| s) neighbou?r(?:s|ing countries)?$", r"(?:countries|nations) (?:bordering|next to|around|near) (?P<x>.+)$",
        r"^what (?:borders|neighbou?rs) (?P<x>.+)$", r"^who (?:borders|are the neighbou?rs of) (?P<x>.+)$")),
    ("area", _rx(r"(?:area|size|surface area|land area) of (?P<x>.+)$",
                 r"^how (?:large|big) is (?P<x>.+?)(?: in area| in square kilometres| in square kilometers)?$",
                 r"^(?P<x>.+?)(?:'s| s) (?:area|size)$", r"how many square (?:kilometres|kilometers|miles) is (?P<x>.+)$")),
    ("calling_code", _rx(r"(?:calling|dialling|dialing|phone|telephone|country) code (?:of|for|in) (?P<x>.+)$")),
]
DEFINE_PATTERNS = _rx(
    r"^(?:what is |what are )?the (?:meaning|meanings|definition|definitions) of (?:the word |the term )?(?P<x>.+)$",
    r"^(?:what does|what do|what did) (?:the word |the term |a |an |the )?(?P<x>.+?) mean$",
    r"^(?:please )?define (?:the word |the term )?(?P<x>.+)$", r"^(?:meaning|definition) of (?P<x>.+)$",
    r"^what is meant by (?P<x>.+)$", r"^what (?:the word |the term )?(?P<x>.+?) means$", r"^what is the word (?P<x>.+)$",
    r"^(?P<x>.+?) means what$", r"^what does it mean to (?P<x>.+)$",
    r"^(?:explain|describe) (?:the word|the term|what) (?P<x>.+?)(?: means| is)?$", r"^what is the sense of (?P<x>.+)$")
SUBJECT_PATTERNS = _rx(
    r"^(?:what|who) (?:is|are|was|were) (?:a |an |the )?(?P<x>.+)$", r"^(?:tell me |talk |say something |say )?about (?P<x>.+)$",
    r"^(?:explain|describe|look up|search for|search|find) (?:me )?(?P<x>.+?)(?: to me| for me)?$",
    r"^(?:what|how much) (?:do|can) you (?:know|tell me|say) about (?P<x>.+)$", r"^(?:information|info|facts|something) (?:about|on) (?P<x>.+)$",
    r"^(?:i want to |i would like to |let us |let's )?(?:learn|know|hear|read) (?:more )?about (?P<x>.+)$", r"^(?P<x>.+?)$")

# the robot's own facts: which question asks for which fact of the persona file (robot.name, robot.facts.KEY)
PERSONA_CUES: list[tuple[str, re.Pattern]] = [
    ("name", re.compile(r"\byour name\b|\bwho are you\b|\bwhat are you called\b|\bwhat (?:should|can|do) i call you\b|\bcalled\b.*\byou\b|"
                        r"\bwho am i talking to\b|"
                        r"\byou have a name\b|\bare you iris\b|\bwho is iris\b")),
    ("height", re.compile(r"\bhow (?:tall|high|big|large|small) are you\b|\byour (?:height|size)\b|\btall\b")),
    ("made_by", re.compile(r"\bwho (?:made|built|created|designed|programmed|invented|developed|constructed) you\b|"
                           r"\b(?:made|built|created|designed) (?:you|by)\b|\bwhere (?:are|do) you (?:from|come from)\b|"
                           r"\bwhere were you (?:made|built|born|created|designed)\b|\byour (?:maker|creator|inventor|builder)s?\b")),
    ("project", re.compile(r"\b(?:which|what) project\b|\byour project\b|\bpart of (?:which|what)\b")),
    ("based_on", re.compile(r"\bbased on\b|\b(?:which|what) (?:paper|research|study|article)\b|\bscience behind you\b|\binspired\b")),
    ("face", re.compile(r"\byour face\b|\byour (?:screen|display)\b|\bdo you have a face\b|\bshow your mood\b")),
    ("senses", re.compile(r"\byour senses\b|\bsensors?\b|\bwhat senses\b|\bhow do you (?:see|hear|sense|perceive)\b|\bcan you (?:see|hear)\b")),
    ("moves_with", re.compile(r"\bhow do you (?:move|get around|walk|travel|go)\b|\bcan you (?:move|walk)\b|\bwheels?\b|\blegs?\b|\bdo you (?:walk|move)\b")),
    ("power", re.compile(r"\bpow(?:er|ers|ered)\b|\bbattery\b|\b(?:do|what do) you eat\b|\bcharg(?:e|ing)\b|\benergy source\b|"
                         r"\bwhat do you run on\b|\bfuel\b")),
    ("drives", re.compile(r"\byour (?:drives|needs|motivations)\b|\bwhat (?:drives|motivates) you\b|\bwhat do you need\b")),
    ("languages", re.compile(r"\blanguages?\b.*\byou\b|\byou speak\b|\bspeak (?:chinese|french|german|spanish|japanese|english)\b")),
    ("memory", re.compile(r"\bremember\b|\byour memory\b|\bforget\b")),
    ("online_only", re.compile(r"\b(?:online|internet|offline|web)\b")),
    ("cannot", re.compile(r"\bcannot you\b|\bcan you not\b|\bwhat can(?:not|'t| not) you do\b|\bwhat are you (?:unable|not able)\b|\byour limit|"
                          r"\bcan you (?:climb|cook|drive|smell|taste|fly|swim)\b|\bwhat you cannot\b")),
    ("kind", re.compile(r"\bwhat (?:are|kind of (?:robot|thing|machine) are|type of (?:robot|machine) are|exactly are) you\b|\bare you a robot\b|"
                        r"\bwhat is iris\b|\btell me about (?:you|yourself)\b|\bdescribe yourself\b|\bintroduce yourself\b|\bwho are you\b")),
]
_YOU = re.compile(r"\b(?:you|your|yours|yourself|iris)\b")
_ASKS_ABOUT_OTHER = re.compile(r"^(?:do|can|could|would) you (?:know|tell|say|find|look|explain|define|show)\b|\byou know\b")


def _number(n: float) -> str:
    return f"{int(round(n)):,}"


def _join(items: Sequence[str]) -> str:
    items = list(items)
    if not items:
        return ""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _a(word: str) -> str:
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


class Facts:
    """The sources above, any of which may be None (its questions then go unanswered by it)."""

    def __init__(self, geo: Gazetteer | None = None, wordnet: WordNet | None = None, persona: dict | None = None,
                 articles: KnowledgeBase | None = None):
        self.geo, self.wordnet, self.articles = geo, wordnet, articles
        persona = persona or {}
        self.robot_name = str(persona.get("name") or "Iris")
        self.persona = {str(k): str(v) for k, v in (persona.get("facts") or {}).items()}

    # -- answering ------------------------------------------------------------------------------------------
    def answer(self, text: str, keywords: Sequence[str] = ()) -> Fact | None:
        """The fact a question asks for, or None when no source holds it."""
        q = normalise(text)
        if not q:
            return None
        for relation, pats in GEO_PATTERNS:
            for pat in pats:
                m = pat.search(q)
                if m:
                    fact = self.geo_fact(relation, clean_subject(m.group("x")))
                    if fact is not None:
                        return fact
        fact = self.persona_fact(q)
        if fact is not None:
            return fact
        for pat in DEFINE_PATTERNS:
            m = pat.search(q)
            if m:
                fact = self.define(clean_subject(m.group("x")))
                if fact is not None:
                    return fact
        for pat in SUBJECT_PATTERNS:
            m = pat.search(q)
            if m:
                fact = self.about(clean_subject(m.group("x")))
                if fact is not None:
                    return fact
        return self.search(keywords)

    def about(self, subject: str) -> Fact | None:
        """What the robot knows of a subject: an article of that title, a place, a word."""
        if not subject:
            return None
        art = self.article(subject, exact=True)
        if art is not None:
            return art
        if self.geo is not None:
            place = self.geo.place(subject)
            if place is not None:
                return self.describe_place(place)
            cont = self.geo.continent(subject)
            if cont is not None:
                return self.describe_continent(cont)
        return self.define(subject)

    # -- places ------------------------------------------------------------------------------------------------
    def geo_fact(self, relation: str, subject: str) -> Fact | None:
        g = self.geo
        if g is None or not subject:
            return None
        if relation == "capital_of_city":
            city = g.city(subject)
            ctry = g.capital_of(city) if city is not None else None
            if ctry is None:
                return None
            return Fact(f"{city.name} is the capital of {the_name(ctry.name)} ({GEONAMES}).", GEONAMES, ctry.name, relation,
                        {"country": ctry.name, "capital": city.name})
        if relation == "continent" and g.continent(subject):
            return None
        place = self.resolve(subject)
        if place is None:
            return None
        label = g.label(place)
        ctry = g.country_of(place)
        if relation == "capital":
            if not isinstance(place, Country):
                place = ctry
            if place is None or not place.capital:
                return Fact(f"{place.name if place else subject.title()} has no capital in my data ({GEONAMES}).", GEONAMES,
                            place.name if place else None, relation)
            return Fact(f"{place.capital} is the capital of {the_name(place.name)} ({GEONAMES}).", GEONAMES, place.name, relation,
                        {"country": place.name, "capital": place.capital})
        if relation == "population":
            if not place.population:
                return Fact(f"I have no population figure for {label} ({GEONAMES}).", GEONAMES, place.name, relation)
            return Fact(f"{label} has a population of about {_number(place.population)} ({GEONAMES}).", GEONAMES, place.name, relation,
                        {"population": place.population})
        if relation == "continent":
            if ctry is None or not ctry.continent:
                return None
            where = f"{label} is in {ctry.continent}" + (f" ({ctry.region})" if ctry.region and ctry.region != ctry.continent else "")
            return Fact(f"{where} ({GEONAMES}).", GEONAMES, place.name, relation, {"continent": ctry.continent})
        if relation == "country_of":
            if isinstance(place, Country):
                return self.describe_place(place, relation)
            cap = " and is its capital" if g.capital_of(place) is not None else ""
            return Fact(f"{place.name} is a city in {the_name(ctry.name)}{cap}, in {ctry.continent} ({GEONAMES}).", GEONAMES, place.name, relation,
                        {"country": ctry.name, "lat": place.lat, "lon": place.lon})
        if relation == "timezone":
            tz = g.timezone(place)
            if not tz:
                return None
            extra = ""
            if isinstance(place, Country) and len(place.timezones) > 1:
                extra = f"; the country spans {len(place.timezones)} time zones"
            off = utc_offset(tz)
            return Fact(f"{label} is in the {tz} time zone ({off}){extra} ({GEONAMES}).", GEONAMES, place.name, relation,
                        {"timezone": tz, "utc_offset": off})
        if ctry is None:
            return None
        if relation == "currency":
            if not ctry.currency:
                return None
            code = f" ({ctry.currency_code})" if ctry.currency_code else ""
            return Fact(f"The currency of {the_name(ctry.name)} is the {ctry.currency}{code} ({GEONAMES}).", GEONAMES, ctry.name, relation,
                        {"currency": ctry.currency, "code": ctry.currency_code})
        if relation == "language":
            if not ctry.languages:
                return None
            main, more = ctry.languages[0], list(ctry.languages[1:4])
            also = f"; GeoNames also lists {_join(more)}" if more else ""
            return Fact(f"The main language of {the_name(ctry.name)} is {main}{also} ({GEONAMES}).", GEONAMES, ctry.name, relation,
                        {"languages": list(ctry.languages)})
        if relation == "neighbours":
            names = [g.countries[c].name for c in ctry.neighbours if c in g.countries]
            if not names:
                return Fact(f"{ctry.name} shares no land border with another country ({GEONAMES}).", GEONAMES, ctry.name, relation,
                            {"neighbours": []})
            return Fact(f"{ctry.name} borders {_join(names)} ({GEONAMES}).", GEONAMES, ctry.name, relation, {"neighbours": names})
        if relation == "area":
            if not isinstance(place, Country):
                return self.geo_fact("population", subject)
            if not ctry.area_km2:
                return None
            return Fact(f"{ctry.name} covers {_number(ctry.area_km2)} square kilometres ({GEONAMES}).", GEONAMES, ctry.name, relation,
                        {"area_km2": ctry.area_km2})
        if relation == "calling_code":
            return None
        return None

    def resolve(self, subject: str) -> Country | City | None:
        """The place a subject names, else the place its last words name ("which city is uruguay" -> Uruguay)."""
        place = self.geo.place(subject)
        words = subject.split()
        for i in range(1, len(words)):
            if place is not None:
                break
            place = self.geo.place(" ".join(words[i:]))
        return place

    def describe_place(self, place: Country | City, relation: str = "place") -> Fact:
        g = self.geo
        if isinstance(place, Country):
            parts = [f"{place.name} is a country in {place.continent}" if place.continent else f"{place.name} is a country"]
            if place.capital:
                parts.append(f"its capital is {place.capital}")
            if place.population:
                parts.append(f"it has about {_number(place.population)} people")
            return Fact("; ".join(parts) + f" ({GEONAMES}).", GEONAMES, place.name, relation,
                        {"country": place.name, "capital": place.capital, "population": place.population})
        ctry = g.countries.get(place.country_code)
        cap = g.capital_of(place) is not None
        what = f"the capital of {the_name(ctry.name)}" if cap else f"a city in {the_name(ctry.name)}" if ctry else "a city"
        pop = f", with about {_number(place.population)} people" if place.population else ""
        return Fact(f"{place.name} is {what}{pop} ({GEONAMES}).", GEONAMES, place.name, relation,
                    {"country": ctry.name if ctry else None, "population": place.population, "lat": place.lat, "lon": place.lon})

    def describe_continent(self, name: str) -> Fact:
        g = self.geo
        members = sorted((c for c in g.countries.values() if c.continent == name and c.population), key=lambda c: -c.population)
        big = [c.name for c in members[:4]]
        tail = f"; its most populous countries are {_join(big)}" if big else ""
        return Fact(f"{name} is a continent with {len(members)} countries and territories in my data{tail} ({GEONAMES}).", GEONAMES, name,
                    "continent", {"countries": [c.name for c in members]})

    # -- words -----------------------------------------------------------------------------------------------------
    def senses(self, word: str) -> list[Synset]:
        """The WordNet senses of ``word``, named instances (a person, a city) after the common senses."""
        if self.wordnet is None or not word or len(word) > 60:
            return []
        w = re.sub(r"^(?:to |a |an |the )", "", word.strip())
        ss = self.wordnet.synsets(w)
        if not ss and w.endswith("s"):
            ss = self.wordnet.synsets(w[:-1])
        # a plural the index lists as its own (proper) lemma, e.g. "banks": the base form's senses first
        return sorted(ss, key=lambda s: s.is_instance and not w[:1].isupper())

    def define(self, word: str) -> Fact | None:
        """The meaning of a word (its most frequent WordNet sense, and a second one of another part of speech or
        topic when it has one)."""
        word = word.strip()
        ss = self.senses(word)
        if not ss:
            return None
        first = ss[0]
        base = next((lemma.replace("_", " ") for lemma in first.lemmas if lemma.lower() in self.wordnet.morphy(word, first.pos)), word)
        text = self._gloss(base if not first.is_instance else word, first)
        other = next((s for s in ss[1:] if not s.is_instance and (s.pos != first.pos or s.lexname != first.lexname)), None)
        if other is not None:
            text += f". It can also mean {other.definition}"
        return Fact(f"{text} ({WORDNET}).", WORDNET, word, "definition",
                    {"word": word, "senses": [s.definition for s in ss[:3]], "pos": first.pos})

    @staticmethod
    def _gloss(word: str, s: Synset) -> str:
        d = s.definition
        if s.is_instance:
            return f"{s.name}: {d}"
        if s.pos == "v":
            return f"To {word} means {d}" if d.startswith("to ") else f"To {word} means to {d}"
        return f"{word[:1].upper() + word[1:]} means {d}"

    # -- the robot itself ----------------------------------------------------------------------------------------
    def persona_fact(self, q: str) -> Fact | None:
        """A fact of the robot's persona when the question is about the robot ("how tall are you", "who made you")."""
        if not _YOU.search(q) or (_ASKS_ABOUT_OTHER.search(q) and not re.search(r"\byour(?:self)?\b|\byou (?:are|were)\b", q)):
            return None
        for key, pat in PERSONA_CUES:
            if pat.search(q):
                return self.persona_answer(key)
        return None

    def persona_answer(self, key: str) -> Fact | None:
        name = self.robot_name
        f = self.persona
        if key == "name" or (key == "kind" and not f.get("kind")):
            kind = f", {_a(f['kind'])}" if f.get("kind") else ""
            return Fact(f"I am {name}{kind} ({PERSONA}).", PERSONA, name, "persona", {"fact": "name", "value": name})
        value = f.get(key)
        if value is None:
            return None
        templates = {"kind": "I am {name}, {a_v}", "height": "I am {v} tall", "made_by": "I was made by {v}",
                     "project": "I am part of the {v} project", "based_on": "I am based on {v}", "face": "I have {v}",
                     "senses": "I sense the world with {v}", "moves_with": "I move on {v}", "power": "I run on {v}",
                     "drives": "My drives are {v}", "languages": "I speak {v}", "memory": "I {v}",
                     "online_only": "I need the internet for {v}", "cannot": "I cannot {v}"}
        tpl = templates.get(key, "My {k} is {v}")
        if tpl.startswith("I {v}"):  # "remembers what you say" -> "I remember what you say"
            head, _, rest = value.partition(" ")
            head = {"is": "am", "has": "have", "does": "do"}.get(head, head[:-1] if head.endswith("s") and not head.endswith("ss") else head)
            value = f"{head} {rest}".strip()
        return Fact(tpl.format(name=name, v=value, a_v=_a(value), k=key.replace("_", " ")) + f" ({PERSONA}).", PERSONA, name, "persona",
                    {"fact": key, "value": value})

    # -- the project's articles --------------------------------------------------------------------------------
    def article(self, subject: str, exact: bool = False) -> Fact | None:
        kb = self.articles
        if kb is None:
            return None
        s = subject.lower().strip()
        art = kb.by_title.get(s) or (kb.by_title.get(s[:-1]) if s.endswith("s") else None)
        if art is None or (self.geo is not None and self.geo.place(art.title) is not None):
            return None
        return Fact(f"{art.text} ({ARTICLES})", ARTICLES, art.title, "article", {"topic": art.title})

    def search(self, keywords: Sequence[str]) -> Fact | None:
        """BM25 over the articles for the keyword query; a query of one word WordNet knows: its meaning."""
        words = [w for w in keywords if w]
        if self.articles is not None and words:
            hits = self.articles.search(words, k=1)
            if hits and hits[0][1] >= 2.0 and (self.geo is None or self.geo.place(hits[0][0].title) is None):
                art = hits[0][0]
                return Fact(f"{art.text} ({ARTICLES})", ARTICLES, art.title, "article", {"topic": art.title, "score": hits[0][1]})
        return self.define(words[0]) if len(words) == 1 else None

    # -- related topics --------------------------------------------------------------------------------------------
    def related(self, subject: str) -> Fact | None:
        """Related topics of ``subject`` (an article title, a place or a word), or None when none is known."""
        s = clean_subject(subject.lower())
        if not s:
            return None
        kb = self.articles
        art = self.article(s)
        if art is not None:
            title = art.topic
            topics = kb.related(title)
            return Fact(f"Topics related to {title}: {_join(topics)} ({ARTICLES}).", ARTICLES, title, "related", {"topics": topics})
        if self.geo is not None:
            place = self.geo.place(s)
            if place is not None:
                return self.related_place(place)
        ss = self.senses(s)
        if ss:
            return self.related_word(s, ss[0])
        return None

    def related_place(self, place: Country | City) -> Fact:
        g = self.geo
        if isinstance(place, Country):
            neigh = [g.countries[c].name for c in place.neighbours if c in g.countries][:5]
            cities = [c.name for c in g.largest_cities(place, 4) if c.name != place.capital][:3]
            topics = ([f"its capital {place.capital}"] if place.capital else []) + ([f"its neighbours {_join(neigh)}"] if neigh else []) + \
                     ([f"its cities {_join(cities)}"] if cities else []) + ([f"the continent {place.continent}"] if place.continent else [])
            return Fact(f"Topics related to {place.name}: {'; '.join(topics)} ({GEONAMES}).", GEONAMES, place.name, "related",
                        {"topics": [place.capital, *neigh, *cities, place.continent], "capital": place.capital, "neighbours": neigh})
        ctry = g.countries.get(place.country_code)
        near = g.nearest_cities(place, 3)
        near_s = [f"{c.name} ({_number(distance_km(place.lat, place.lon, c.lat, c.lon))} km)" for c in near]
        topics = ([f"its country {ctry.name}"] if ctry else []) + ([f"nearby cities {_join(near_s)}"] if near_s else []) + \
                 ([f"the time zone {place.timezone}"] if place.timezone else [])
        return Fact(f"Topics related to {place.name}: {'; '.join(topics)} ({GEONAMES}).", GEONAMES, place.name, "related",
                    {"topics": [ctry.name if ctry else None, *[c.name for c in near]], "nearby": [c.name for c in near]})

    def related_word(self, word: str, s: Synset) -> Fact:
        wn = self.wordnet
        broader = [h.name for h in wn.hypernyms(s)][:2]
        narrower = sorted({h.name for h in wn.hyponyms(s)}, key=lambda n: (len(n), n))[:5]
        also = [x.name for x in wn.related(s, ("&", "^", "+", "=", "#p", "%p", "#m", "%m"))][:4]
        synonyms = [lemma.replace("_", " ") for lemma in s.lemmas if lemma.replace("_", " ").lower() != word.lower()][:3]
        parts = []
        if broader:
            parts.append(f"broader: {_join(broader)}")
        if narrower:
            parts.append(f"narrower: {_join(narrower)}")
        if synonyms:
            parts.append(f"the same as {_join(synonyms)}")
        if also:
            parts.append(f"see also {_join(also)}")
        if not parts:
            return Fact(f"I know no topics related to {word} ({WORDNET}).", WORDNET, word, "related", {"topics": []})
        return Fact(f"Topics related to {word}: {'; '.join(parts)} ({WORDNET}).", WORDNET, word, "related",
                    {"topics": broader + narrower + synonyms + also, "broader": broader, "narrower": narrower})


def utc_offset(tz: str, when=None) -> str:
    """``"UTC+03:00"`` for an IANA zone now (or at ``when``); ``"UTC"`` when the zone is not known."""
    import datetime as dt
    from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

    try:
        now = (when or dt.datetime.now(dt.timezone.utc)).astimezone(ZoneInfo(tz))
    except (ZoneInfoNotFoundError, ValueError):
        return "UTC"
    off = now.utcoffset() or dt.timedelta(0)
    minutes = int(off.total_seconds() // 60)
    sign = "+" if minutes >= 0 else "-"
    return f"UTC{sign}{abs(minutes) // 60:02d}:{abs(minutes) % 60:02d}"


def load_persona(path: str | Path = PERSONA_PATH) -> dict | None:
    """``robot`` of the persona file (``name`` and ``facts``), or None with a warning when it cannot be read."""
    import yaml

    p = repo_path(path)
    try:
        doc = yaml.safe_load(Path(p).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as exc:
        log.warning("no persona at %s (%s): the robot answers no questions about itself", p, exc)
        return None
    robot = doc.get("robot") if isinstance(doc, dict) else None
    if not isinstance(robot, dict) or not isinstance(robot.get("facts", {}), dict):
        log.warning("%s: no 'robot' mapping with 'facts': the robot answers no questions about itself", p)
        return None
    return robot


_PERSONAS: dict[str, dict | None] = {}


def default_facts(articles: KnowledgeBase | None = None, persona: str | Path = PERSONA_PATH) -> Facts:
    """:class:`Facts` over the installed gazetteer and WordNet (shared, loaded once) and the persona file."""
    from irobotics.apps.geo import default_gazetteer
    from irobotics.apps.wordnet import default_wordnet

    key = str(persona)
    if key not in _PERSONAS:
        _PERSONAS[key] = load_persona(persona)
    return Facts(default_gazetteer(), default_wordnet(), _PERSONAS[key], articles)
