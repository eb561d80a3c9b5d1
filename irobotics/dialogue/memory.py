"""What the robot remembers of one conversation: the facts a person gives about themselves (Wu et al. 2019,
Section III-C leaves the chit-chat without memory; a robot that forgets a name it was told one turn ago is not
worth talking to).

:class:`SessionMemory` reads every utterance of the person:

* **Facts.** Patterns for five slots -- ``name`` ("my name is Zanele", "call me Pip", "Lars here", "i'm Zainab"),
  ``pet`` ("i have a dog called Rex", "my pug is called Potato", "our cat Simba"), ``home`` ("i live in Lisbon",
  "i'm from Lima", "we moved to Auckland", "i grew up in Istanbul"), ``likes`` ("i love jazz", "my favourite dish
  is paella", "i'm crazy about origami") and ``job`` ("i'm a paramedic", "i work as a hairdresser"). Every other
  first-person statement is kept as a *note* (its words and the sentence with the pronouns turned round).
* **Recall.** A question about the person ("what's my name?", "what do i do for a living?", "which band did i say
  i love?") is answered from the slot its cue words name (:data:`RECALL_CUES`), else from the note or fact
  whose words it shares most; an unknown slot gets an honest "you haven't told me".

Names are told from ordinary words by the word list of the sentence encoder's tokenizer (30,522 WordPiece
entries): "i'm tired" is no name, "i'm Zainab" is, and "my name is john" is too (the pattern says so).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache

REFLECT = {"i": "you", "me": "you", "my": "your", "mine": "yours", "myself": "yourself", "am": "are", "i'm": "you're",
           "im": "you're", "i've": "you've", "i'll": "you'll", "i'd": "you'd", "we": "you", "us": "you", "our": "your",
           "ours": "yours", "we're": "you're", "we've": "you've", "was": "were"}
_WORD = re.compile(r"[A-Za-z][A-Za-z'\-]*")
_SENT = re.compile(r"(?<=[.!?;])\s+|\s*,\s*(?:but|and|so)\s+|\s+but\s+")
NOT_NAMES = frozenset(
    "a an the here there so very just really not from going gonna back fine good ok okay well sorry sure tired happy sad "
    "bored busy home done new old glad excited hungry thirsty sick ill cold hot scared afraid lonely stressed nervous "
    "great alright right married single still also only always never doing feeling looking trying working living staying "
    "visiting studying thinking talking asking curious interested into crazy learning about in at on with i i'm im me we you "
    "it it's its this that he she they".split())
PLACE_STOP = frozenset("the a an my our this that here there home work school town city country".split())
RECALL_CUES = {
    "name": re.compile(r"\b(name|called|call me|call you|who am i)\b", re.I),
    "pet": re.compile(r"\b(pet|dog|cat|puppy|kitten|hamster|parrot|bird|rabbit|bunny|fish|turtle|tortoise|snake|lizard|horse|"
                      r"pony|ferret|budgie|gecko|iguana|pug|cockatoo|goldfish|guinea pig|mouse|rat|hedgehog)'?s?\b", re.I),
    "job": re.compile(r"\b(job|work|for a living|profession|trade|career|occupation|what do i do)\b", re.I),
    "home": re.compile(r"\b(where|city|town|country|live|living|from|moved|grew up|home)\b", re.I),
    "likes": re.compile(r"\b(like|love|favou?rite|enjoy|into|crazy about|best|prefer|fan)\b", re.I),
}
_RECALL = re.compile(
    r"\b(do you (still )?(remember|recall)|can you (remember|recall)|do you (still )?know (my|what my|what i|where i|who i|what (do|did) i)|"
    r"did i (say|tell|mention)|have i told you|i (told|said)|remind me|again\b)|"
    r"^(so |and |ok |okay )?(what|whats|what's|which|who|how)('s| is| was| are| were)? (my|our|mine)\b|"
    r"^(so |and |ok |okay )?(what|whats|what's|which|where|who)\b.{0,30}\b(do|did|am|was|were) (i|we)\b.{0,20}"
    r"\b(live|living|from|called|call|do|work|working|grow|grew|moved|move|like|love|enjoy|prefer|name|visiting|say|mention|crazy|into|"
    r"fan|keen|obsessed|passionate)\b|"
    r"^(so |and |ok |okay )?who am i\b|^(so |and |ok |okay )?what am i( called)?\b|what (do|does) (people|they|friends|everyone|everybody|my \w+) call me|"
    r"what (can|should|do) you call me",
    re.I)
_ADVICE = re.compile(r"\b(should i|shall i|can i|could i|do i need|would i|will i|am i going|could learn|can learn|do you think|"
                     r"recommend|suggest|any tips|ideas?|how (do|can|should|could) i)\b", re.I)
_PETS = ("dog", "cat", "puppy", "kitten", "hamster", "parrot", "bird", "rabbit", "bunny", "fish", "turtle", "tortoise", "snake",
         "lizard", "horse", "pony", "ferret", "budgie", "gecko", "iguana", "pug", "cockatoo", "goldfish", "guinea pig", "mouse",
         "rat", "hedgehog", "chameleon", "canary", "labrador", "poodle", "terrier", "beagle", "corgi", "husky", "tabby", "pig",
         "goat", "chicken", "duck", "frog", "axolotl", "chinchilla", "cockatiel", "dachshund", "spaniel", "collie", "retriever")
_PET = "(?P<kind>" + "|".join(sorted(_PETS, key=len, reverse=True)) + ")s?"
_NAME_TOKEN = r"(?P<name>[A-Za-z][A-Za-z'\-]*(?: [A-Z][A-Za-z'\-]*)?)"
_PLACE = r"(?P<place>[A-Za-z][A-Za-z.'\-]*(?: [A-Za-z][A-Za-z.'\-]*){0,2})"
NAME_PATTERNS = [
    (re.compile(r"\bmy name(?:'s| is) " + _NAME_TOKEN, re.I), True),
    (re.compile(r"\b(?:you can |please )?call me " + _NAME_TOKEN, re.I), True),
    (re.compile(r"\b(?:people|everyone|everybody|my friends|they) calls? me " + _NAME_TOKEN, re.I), True),
    (re.compile(r"\bname'?s " + _NAME_TOKEN, re.I), True),
    (re.compile(r"^(?:hi|hello|hey)?,? ?" + _NAME_TOKEN + r" here\b", re.I), False),
    (re.compile(r"\b(?:i'm|i am|im|this is|it's) " + _NAME_TOKEN, re.I), False),
]
_HAVE = r"\b(?:i|we)(?: have|'ve got| have got| got| own) (?:a|an|two|three|\w+) (?:\w+ )?"
PET_PATTERNS = [
    re.compile(_HAVE + _PET + r"(?: called| named|,)? (?P<name>[A-Z][a-z'\-]+(?: and [A-Z][a-z'\-]+)?)"),
    re.compile(_HAVE + _PET + r" (?:called|named) (?P<name>[A-Za-z][a-z'\-]+)", re.I),
    re.compile(r"\b(?:my|our) (?:\w+ )?" + _PET + r"(?:'s name is| is called| is named|, | called | named | ) ?(?P<name>[A-Z][a-z'\-]+)"),
    re.compile(r"\b(?:my|our) (?:\w+ )?" + _PET + r"(?:'s name is| is called| is named| called| named) (?P<name>[A-Za-z][a-z'\-]+)", re.I),
]
HOME_PATTERNS = [
    (re.compile(r"\b(?:i|we) (?:now |currently )?live (?:now )?in " + _PLACE, re.I), "lives in"),
    (re.compile(r"\b(?:i'm|i am|im|we're|we are) (?:now |currently )?(?:living|based|staying) in " + _PLACE, re.I), "lives in"),
    (re.compile(r"\b(?:i|we) (?:just |recently )?moved to " + _PLACE, re.I), "moved to"),
    (re.compile(r"\b(?:i'm|i am|im) (?:visiting )?from " + _PLACE, re.I), "is from"),
    (re.compile(r"\b(?:i|we) (?:come|came) from " + _PLACE, re.I), "is from"),
    (re.compile(r"\b(?:i|we) grew up in " + _PLACE, re.I), "grew up in"),
    (re.compile(r"\bmy home ?town is " + _PLACE, re.I), "is from"),
]
LIKE_PATTERNS = [
    re.compile(r"\bmy (?:very )?favou?rite (?P<what>[a-z]+(?: [a-z]+)?) (?:is|are) (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?:i|we) (?:really |just |absolutely |totally )?(?:love|like|enjoy|adore|prefer) (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?:i'm|i am|im) (?:really |so |totally )?(?:into|crazy about|obsessed with|a big fan of|a fan of|passionate about) "
               r"(?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?P<value>[A-Za-z][^.,!?;]*?) (?:is|are) my (?:very )?favou?rite(?: (?P<what>[a-z]+))?\b", re.I),
]
JOB_PATTERNS = [
    re.compile(r"\bi work as (?:a |an )?(?P<job>[a-z]+(?: [a-z]+)?)", re.I),
    re.compile(r"\bmy (?:job|profession|occupation|trade) is (?:a |an |being a |being an )?(?P<job>[a-z]+(?: [a-z]+)?)", re.I),
    re.compile(r"\b(?:i'm|i am|im) (?:a|an) (?P<job>[a-z]+(?: [a-z]+)?)\b", re.I),
]
NOT_JOBS = frozenset("big fan bit little lot huge real good bad new old very total person human girl boy guy man woman kid "
                     "robot friend fan mom dad mother father parent grandma grandpa beginner natural night morning early "
                     "regular".split())


@lru_cache(maxsize=1)
def word_list() -> frozenset[str]:
    """The whole-word entries of MiniLM's (BERT's uncased) WordPiece vocabulary: ordinary English words."""
    from irobotics.agents.chitchat.encoder import known_words

    return known_words()


def reflect(text: str) -> str:
    """The person's words said back to them: "i love my dog" -> "you love your dog"."""
    out = []
    for tok in re.findall(r"[A-Za-z']+|[^A-Za-z'\s]+", text):
        low = tok.lower()
        out.append(REFLECT.get(low, tok) if low in REFLECT else tok)
    s = " ".join(out)
    s = re.sub(r" ([,.!?;:])", r"\1", s)
    return re.sub(r"\byou is\b", "you are", s)


def words(text: str) -> set[str]:
    return {w.lower().strip("'") for w in _WORD.findall(text)}


_STOP = frozenset("i me my mine we our you your a an the is are am was were do does did what which where who how "
                  "remember recall know tell say said told again still can could please of to in at for on and or "
                  "that this it s m re ve".split())


def _clean_value(v: str) -> str:
    v = re.sub(r"\s+", " ", v).strip(" .,!?;'\"")
    v = re.split(r"\b(?:because|but|and i|since|so|when|although|though|if|these days|nowadays|right now|last|next|this)\b", v)[0]
    return v.strip()


@dataclass
class Fact:
    slot: str  # name, pet, home, likes, job, or note
    value: str
    said: str  # the person's sentence, reflected ("you love blues music")
    key: str = ""  # pet kind, favourite category, home relation


@dataclass
class SessionMemory:
    """The facts of one conversation (see the module docstring); ``observe`` every utterance of the person."""

    facts: list[Fact] = field(default_factory=list)
    limit: int = 64

    def get(self, slot: str) -> list[Fact]:
        return [f for f in self.facts if f.slot == slot]

    @property
    def name(self) -> str | None:
        names = self.get("name")
        return names[-1].value if names else None

    def _add(self, fact: Fact) -> None:
        self.facts = [f for f in self.facts if not (f.slot == fact.slot and f.key == fact.key and f.slot != "note"
                                                   and f.slot not in ("likes",))] + [fact]
        del self.facts[:-self.limit]

    # -- reading what the person says ------------------------------------------------------------
    def observe(self, text: str) -> list[Fact]:
        """Store the facts ``text`` gives (a question gives none); return them."""
        found: list[Fact] = []
        for sentence in [s for s in _SENT.split(text) if s and s.strip()]:
            s = sentence.strip()
            if s.endswith("?") or re.match(r"^(what|which|where|who|how|why|when|do|does|did|can|could|are|is|will|would)\b", s, re.I):
                continue
            found += self._facts_of(s)
        for f in found:
            self._add(f)
        return found

    def _facts_of(self, s: str) -> list[Fact]:
        out: list[Fact] = []
        said = reflect(s)
        for pattern, explicit in NAME_PATTERNS:
            m = pattern.search(s)
            if m:
                name = m.group("name").strip()
                first = name.split()[0]
                if first.lower() in NOT_NAMES:
                    continue
                if not explicit and not (first[0].isupper() or first.lower() not in word_list()):
                    continue
                if not explicit and " " in name and name.split()[1].lower() in word_list():
                    name = first
                if name.lower().startswith(("mr ", "mrs ", "ms ", "dr ", "miss ")) or first.lower() in ("mr", "mrs", "ms", "dr"):
                    name = " ".join(w.capitalize() if w.islower() else w for w in name.split())
                else:
                    name = " ".join(w[:1].upper() + w[1:] for w in name.split())
                out.append(Fact("name", name, said))
                break
        for pattern in PET_PATTERNS:
            m = pattern.search(s)
            if m:
                kind, name = m.group("kind").lower(), m.group("name")
                if name.lower() in ("is", "was", "who", "that", "and", "but", "called", "named"):
                    continue
                names = [n[:1].upper() + n[1:] for n in re.split(r" and ", name)]
                for n in names:
                    out.append(Fact("pet", n, said, key=kind))
                break
        for pattern, relation in HOME_PATTERNS:
            m = pattern.search(s)
            if m:
                place = _clean_value(m.group("place"))
                place = " ".join(w for w in place.split() if w.lower() not in PLACE_STOP) if place.lower().split()[0] in PLACE_STOP else place
                if place and place.lower() not in ("here", "there", "home", "the city", "town"):
                    place = " ".join(w[:1].upper() + w[1:] for w in place.split())
                    out.append(Fact("home", place, said, key=relation))
        for pattern in LIKE_PATTERNS:
            m = pattern.search(s)
            if m:
                value = _clean_value(m.group("value"))
                what = (m.groupdict().get("what") or "").lower()
                if value and not re.match(r"^(you|it|that|this|to (be|do|go)|being|them|him|her)\b", value, re.I) and len(value.split()) <= 6:
                    out.append(Fact("likes", value, said, key=what))
                break
        for pattern in JOB_PATTERNS:
            m = pattern.search(s)
            if m:
                job = m.group("job").lower().split()
                if job and job[0] not in NOT_JOBS and not (len(job) > 1 and job[1] in ("of", "fan", "bit")):
                    agent_noun = len(job) > 1 and job[1].endswith(("er", "or", "ist", "ian", "ant", "ent", "eer", "man", "woman"))
                    job = job if len(job) == 1 or job[1] not in word_list() or agent_noun else job[:1]
                    if job[0].endswith(("ed", "ing", "ly")) or job[0] in word_list() and job[0] in NOT_NAMES:
                        continue
                    out.append(Fact("job", " ".join(job), said))
                    break
        if not out and re.search(r"\b(i|i'm|im|my|mine|we|our)\b", s, re.I) and len(words(s) - _STOP) >= 1:
            out.append(Fact("note", s, said))
        return out

    # -- answering a question about the person ---------------------------------------------------
    def is_recall(self, text: str) -> bool:
        """Is ``text`` (its last sentence) a question about what the person said of themselves?"""
        parts = [x for x in re.split(r"(?<=[.!])\s+", text.strip()) if x]
        t = parts[-1] if parts else text.strip()
        if not (t.endswith("?") or re.match(r"^(what|which|where|who|do you|can you|remind)\b", t, re.I)):
            return False
        if _ADVICE.search(t):
            return False
        return bool(_RECALL.search(t)) and bool(re.search(r"\b(my|i|me|mine|we|our)\b", t, re.I))

    def recall(self, text: str) -> tuple[str, Fact | None] | None:
        """``(answer, fact)`` for a question about the person (``fact`` None: they have not said), None otherwise."""
        if not self.is_recall(text):
            return None
        slot = next((s for s, cue in RECALL_CUES.items() if cue.search(text)), None)
        q = words(text) - _STOP
        if slot == "pet" or (slot == "name" and RECALL_CUES["pet"].search(text)):
            pets = self.get("pet")
            kind = RECALL_CUES["pet"].search(text).group(1).lower().rstrip("'s") if RECALL_CUES["pet"].search(text) else ""
            match = [f for f in pets if f.key.startswith(kind) or kind.startswith(f.key)] or ([pets[-1]] if pets and kind == "pet" else [])
            if match:
                f = match[-1]
                return (f"Your {f.key} is called {f.value}." if len(match) == 1 else
                        f"Your {f.key}s are called {', '.join(x.value for x in match[:-1])} and {match[-1].value}."), f
            if not pets:
                return "I don't think you've told me about a pet yet. What's its name?", None
        if slot == "name":
            f = self.get("name")
            if f:
                return f"Your name is {f[-1].value}.", f[-1]
            return "I don't think you've told me your name yet. What is it?", None
        if slot == "job":
            f = self.get("job")
            if f:
                return f"You told me you're {'an' if f[-1].value[0] in 'aeiou' else 'a'} {f[-1].value}.", f[-1]
        if slot == "home":
            f = self.get("home")
            if f:
                want = "is from" if re.search(r"\bfrom\b", text, re.I) else "grew up in" if "grew up" in text.lower() else None
                pick = [x for x in f if x.key == want] or f
                return f"You told me {_said(pick[-1])}.", pick[-1]
        if slot == "likes" or slot is None:
            f = self.get("likes")
            best = max(f, key=lambda x: (len(q & (words(x.said) | {x.key})), f.index(x)), default=None)
            if best is not None and (slot == "likes" or q & words(best.said)):
                return f"You told me {_said(best)}.", best
        notes = [x for x in self.facts if x.slot in ("note", "likes", "job", "home")]
        best = max(notes, key=lambda x: (len(q & words(x.said)), notes.index(x)), default=None)
        if best is not None and (q & words(best.said) or (not q - {"again", "what's", "whats", "say", "said"} and slot is None)):
            return f"You told me {_said(best)}.", best
        what = {"name": "your name", "job": "what you do", "home": "where you live", "likes": "what you like",
                "pet": "your pet"}.get(slot or "", "that")
        return f"I don't think you've told me {what} yet.", None

    # -- what the robot says when it hears a fact ------------------------------------------------
    @staticmethod
    def acknowledge(fact: Fact) -> str | None:
        """A reply that shows the fact was heard (None for notes)."""
        if fact.slot == "name":
            return f"Nice to meet you, {fact.value}! I'm Iris."
        if fact.slot == "pet":
            return f"{fact.value} is a lovely name for a {fact.key}! How long have you had them?"
        if fact.slot == "home":
            return {"grew up in": f"{fact.value}! What was it like growing up there?",
                    "moved to": f"{fact.value}! How are you settling in?"}.get(fact.key, f"{fact.value}! What do you like most about it?")
        if fact.slot == "likes":
            return f"{fact.value[:1].upper() + fact.value[1:]}, nice choice! What do you like most about it?"
        if fact.slot == "job":
            return f"Being {'an' if fact.value[0] in 'aeiou' else 'a'} {fact.value} sounds interesting. Do you enjoy it?"
        return None


def _said(f: Fact) -> str:
    """What the person said, in the second person, with the remembered value written as it was stored
    ("you live in Durban", not "durban")."""
    return re.sub(re.escape(f.value), lambda _: f.value, f.said, flags=re.I) if f.value else f.said
