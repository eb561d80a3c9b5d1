"""What the robot remembers of one conversation: the facts a person gives about themselves (Wu et al. 2019,
Section III-C leaves the chit-chat without memory; a robot that forgets a name it was told one turn ago is not
worth talking to).

:class:`SessionMemory` reads every utterance of the person:

* **Facts.** Patterns for five slots -- ``name`` ("my name is Zanele", "call me Pip", "i go by Sam", "Lars here",
  "i'm Zainab"), ``pet`` ("i have a dog called Rex", "my pug is called Potato", "our cat Simba", "meet Waffles, my
  corgi", "we got a kitten and named her Pixel": the pet words of :data:`SPECIES`, breeds told to their species),
  ``home`` ("i live in Lisbon", "i'm from Lima", "home for me is Chennai", "i'm a Melbourne girl", "i grew up in
  Istanbul"), ``likes`` ("i love jazz", "my favourite dish is paella", "i can't get enough of chess", "nothing beats
  mint tea") and ``job`` ("i'm a paramedic", "i work in a lab as a chemist"). Every other first-person statement is
  kept as a *note* (its words and the sentence with the pronouns turned round). A weak cue ("it's Tan-dee-weh", "i'm
  Eighty-two") never replaces a name the person gave plainly ("my name is Thandiwe").
* **Recall.** A question about the person ("what's my name?", "can you say my name?", "what's the name of my parrot?",
  "which band did i say i love?", "where am i based?") is answered from the slot its cue words name
  (:data:`RECALL_CUES`), else from the note or fact whose words it shares most; an unknown slot gets an honest "you
  haven't told me". (The sentence encoder's cosine was tried for the notes that share no word with the question: on
  the development checks it ranked "i'm so tired today" above "i drive buses for the city" for "what's my job?".)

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
_SENT = re.compile(r"(?<!\bMr\.)(?<!\bMrs\.)(?<!\bMs\.)(?<!\bDr\.)(?<!\bSt\.)(?<=[.!?;])\s+|\s*,\s*(?:but|and|so)\s+|\s+but\s+")
NOT_NAMES = frozenset(
    "a an the here there so very just really not from going gonna back fine good ok okay well sorry sure tired happy sad "
    "bored busy home done new old glad excited hungry thirsty sick ill cold hot scared afraid lonely stressed nervous "
    "great alright right married single still also only always never doing feeling looking trying working living staying "
    "visiting studying thinking talking asking curious interested into crazy learning about in at on with i i'm im me we you "
    "it it's its this that he she they based originally currently now retired unemployed himself herself itself "
    "monday tuesday wednesday thursday friday saturday sunday january february march april june july august september "
    "october november december my our your his their lol haha hahaha hehe hmm hm um umm uh yeah yep yup nope omg ugh aww wow lmao rofl idk btw brb "
    "thx ty kk bye cya yay meh nah i'll i'd i've we'll we'd we've you'll you'd he'll she'll they'll it'll ".split())
NUMBER_WORDS = frozenset(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen seventeen "
    "eighteen nineteen twenty thirty forty fifty sixty seventy eighty ninety hundred".split())
PLACE_STOP = frozenset("the a an my our this that here there home work school town city country".split())
SPECIES = {
    "dog": "dog puppy pup pug labrador lab poodle terrier beagle corgi husky dachshund spaniel collie retriever greyhound "
           "shepherd dalmatian bulldog chihuahua pomeranian schnauzer rottweiler doberman pitbull mutt whippet sheepdog "
           "labradoodle cockapoo staffie",
    "cat": "cat kitten kitty tabby tomcat siamese",
    "bird": "bird parrot budgie cockatoo cockatiel canary parakeet macaw lovebird finch chicken hen rooster duck goose",
    "fish": "fish goldfish koi betta guppy",
    "rabbit": "rabbit bunny",
    "rodent": "hamster mouse rat gerbil chinchilla ferret hedgehog degu",
    "reptile": "dragon turtle tortoise snake lizard gecko iguana chameleon python axolotl frog newt salamander",
    "horse": "horse pony donkey",
    "farm": "pig goat sheep lamb cow alpaca llama",
    "other": "tarantula spider crab snail pet",
}
KIND_SPECIES = {k: sp for sp, kinds in SPECIES.items() for k in kinds.split()} | {"guinea pig": "rodent"}
_KINDS = "|".join(sorted(KIND_SPECIES, key=len, reverse=True))
_PET = r"(?P<kind>(?i:" + _KINDS + r"))(?:s|es)?"
RECALL_CUES = {
    "name": re.compile(r"\b(names?|called|call me|call you|who am i|who i am|go by|who('s| is|s) talking|who you're talking to|"
                       r"who you are talking to)\b", re.I),
    "pet": re.compile(r"\b(" + _KINDS + r")(?:'s|s'|s|es)?\b", re.I),
    "job": re.compile(r"\b(job|work|for a living|make (my|a) living|make (my|the) money|earn (my|a) living|line of work|pays the bills|"
                      r"profession|trade|career|occupation|what do i do|what i do)\b", re.I),
    "home": re.compile(r"\b(where|where's|wheres|whered|where'd|city|town|country|live|living|from|moved|moving|grew up|home|hometown|based|born|"
                       r"raised)\b", re.I),
    "likes": re.compile(r"\b(support|team|like|love|favou?rite|enjoy|into|crazy about|mad about|best|prefer|fan|hobby|hobbies|pastime|obsessed|"
                        r"obsession|passion|can't live without|drink|food|dish|music|band|song|sport|film|movie|book|game|show|team|"
                        r"colou?r|unwind|relax)\b", re.I),
}
_FIRST = re.compile(r"\b(my|i|me|mine|we|our|i'm|im)\b|\bwho(?:'s| is|s) talking\b|\bwho you(?:'re| are) talking to\b", re.I)
_ASKS = re.compile(r"^((so|and|ok|okay|hey|um|quick test:?|pop quiz:?|quiz:?|quick one|now|then|alright|right|well),? )*(what|whats|what's|which|where|"
                   r"where's|wheres|who|who's|whos|guess|name|i wonder|wonder|"
                   r"how|do you|can you|could you|remind|tell me|please (tell|say|remind)|say|you remember|you know|you still know|if |whered|"
                   r"where'd|wheres)\b",
                   re.I)
_CHALLENGE = re.compile(r"\b((i )?bet (you|u) (can't|cannot|cant|don't|dont|won't|forgot|have forgotten)|say my name|"
                        r"(you|u) (probably |prob |already )?(forgot|don't remember|dont remember)|test(ing)? your memory)\b", re.I)
_NOT_RECALL = re.compile(r"\b(who am i (talking|speaking|chatting) (to|with)|who is this|what i mean|what i'm saying|"
                         r"what's (up|wrong) with|what happened to|how is|how's|how are|"
                         r"do you (like|love|hate)|what do you think|what would you (do|recommend)|is it (ok|okay|safe|normal))\b", re.I)
_RECALL = re.compile(
    r"\b(do you (still )?(remember|recall)|can you (remember|recall)|can you (say|tell me) (my|what my|what i|where i|who i|what (do|did) i)|"
    r"do you (still )?know (my|what my|what i|where i|who i|what (do|did) i)|"
    r"did i (say|tell|mention)|have i told you|i (told|said|mentioned)|remind me|again\b|you (still )?(remember|recall)\b|"
    r"you (still )?know (my|what my|what i|where i|who i|what (do|did) i))|"
    r"^(so |and |ok |okay )?(what|whats|what's|which|who|how)('s| is| was| are| were)? (the \w+ of |the \w+ for )?(my|our|mine)\b|"
    r"^(and |so )?(the |and the )?names? of (my|our)\b|"
    r"^(so |and |ok |okay )?(what|whats|what's|which|where|who)\b.{0,30}\b(do|did|am|was|were) (i|we)\b.{0,20}"
    r"\b(live|living|from|called|call|do|work|working|grow|grew|moved|move|like|love|enjoy|prefer|name|visiting|say|mention|crazy|into|"
    r"fan|keen|obsessed|passionate|based|go by|adore|born|raised|hooked|ask|tell|told|want|give|gave|use|share|shared)\b|"
    r"^(so |and |ok |okay )?(what|which|where)\b.{0,30}\b(is|are) (my|our)\b|"
    r"^(so |and |ok |okay )?where (is|was) home\b|^(so |and |ok |okay )?(which|what|who) of (my|our)\b|"
    r"^(so |and |ok |okay )?who am i\b|^(so |and |ok |okay )?what am i( called)?\b|what (do|does) (people|they|friends|everyone|everybody|my \w+) call me|"
    r"what (can|should|do) you call me",
    re.I)
_PRONOUN_NAME = re.compile(r"\b(what('s| is| was)|whats|do you (remember|know)|remind me( of)?)\b.{0,12}\b(his|her|its|their) names?\b", re.I)
_ADVICE = re.compile(r"\b(should (i|we)|shall (i|we)|can we|could we|can i|could i|do i need|would i|will i|am i going|could learn|can learn|do you think|"
                     r"recommend|suggest|any tips|ideas?|"
                     r"how (do|can|should|could) i(?! (like|love|enjoy|prefer|make (my|a) living|make (my|the) money|earn)))\b", re.I)
_WH = re.compile(r"\b(what|whats|what's|wht|wat|where|wheres|where's|which|who|whos|who's|remember|(do|did|am|was) i)\b", re.I)
READER_SURE = 0.25  # the reader's value is taken when at least this probable (twice that for a doubtful question)
_NAME_TOKEN = r"(?P<name>[A-Za-z][A-Za-z'\-]*(?: [A-Z][A-Za-z'\-]*)?)"
_PLACE = r"(?P<place>[A-Za-z][A-Za-z.'\-]*(?: [A-Za-z][A-Za-z.'\-]*){0,2})"
_GREETING = (r"^(?:(?:hi|hello|hey|hiya|heya|yo|oh|well|ok|okay|sorry|evening|morning|good (?:morning|evening|afternoon)|hola|bonjour)"
             r"(?: there| robot| iris| again| everyone)?[,!.]? )?")
# (pattern, strength): 2 the person names themselves plainly, 1 a cue a later plain name may correct, 0 a weak cue
NAME_PATTERNS = [
    (re.compile(r"\bmy (?:real |actual |full |first |proper |given )?name(?:'s| is) " + _NAME_TOKEN, re.I), 2),
    (re.compile(r"\b(?:you can |please |just )?call me " + _NAME_TOKEN, re.I), 2),
    (re.compile(r"\b(?:people|everyone|everybody|my friends|they|most people) (?:usually |just )?calls? me " + _NAME_TOKEN, re.I), 2),
    (re.compile(r"\bi (?:usually |mostly |just )?go by " + _NAME_TOKEN, re.I), 1),
    (re.compile(r"\b(?:i'm|i am|im) called " + _NAME_TOKEN, re.I), 2),
    (re.compile(r"\bname'?s " + _NAME_TOKEN, re.I), 2),
    (re.compile(_GREETING + _NAME_TOKEN + r" (?:here|speaking)\b", re.I), 1),
    (re.compile(r"\b(?:i'm|i am|im) " + _NAME_TOKEN, re.I), 1),
    (re.compile(r"\b(?:me llamo|mi nombre es|je m'appelle|ich heisse|mi chiamo|meu nome e) " + _NAME_TOKEN, re.I), 2),
    (re.compile(r"\b(?:soy|je suis|ich bin|sono|eu sou) " + _NAME_TOKEN, re.I), 1),
    (re.compile(_GREETING + r"(?:this is|it's|its|it is)(?: me,?| just me,?)? " + _NAME_TOKEN, re.I), 0),
]
_HAVE = r"\b(?i:i|we)(?: have| 've got|'ve got| have got| got| own| adopted| rescued| just got| bought)(?: a| an| two| three| \w+)(?: \w+)?? "
_TITLE = r"(?:(?:Mr|Mrs|Miss|Ms|Dr|Sir|Lady|Lord|Captain|Professor|Princess|Prince|King|Queen|Little|Big|Baby)\.? )?"
_PET_NAME = r"(?P<name>" + _TITLE + r"[A-Z][a-z'\-]+(?:(?:,| and|, and) [A-Z][a-z'\-]+)*)"
_PET_NAME_ANY = r"(?P<name>" + _TITLE + r"[A-Za-z][a-z'\-]+(?: and [A-Za-z][a-z'\-]+)?)"
_NAMED = r"(?:named (?:him|her|it|them)|called (?:him|her|it|them)|is called|is named|'s called|'s named|name is|name's|names are|called|named)"
PET_PATTERNS = [
    re.compile(_HAVE + _PET + r"(?: called| named|,)? " + _PET_NAME),
    re.compile(r"\b(?i:my|our|the|a|an) (?:[\w']+ ){0,2}?" + _PET + r"(?:'s name is| is called| is named|, | called | named | is | ) ?" + _PET_NAME),
    re.compile(r"\b" + _PET + r"\b[^.!?;]{0,40}?\b" + _NAMED + r" " + _PET_NAME_ANY, re.I),
    re.compile(r"\b(?i:meet|this is|that's|say hi to|say hello to) " + _PET_NAME + r",? (?i:my|our|the) (?:\w+ ){0,2}" + _PET + r"\b"),
    re.compile(r"\b" + _PET_NAME + r" (?:is|'s) (?i:my|our) (?:[\w']+ )?" + _PET + r"\b"),
    re.compile(r"\b" + _PET_NAME + r" the (?:\w+ )?" + _PET + r"\b"),
    re.compile(r"\b" + _PET_NAME + r", (?i:my|our) (?:[\w']+ )?" + _PET + r"\b"),
    re.compile(r"\b(?i:my|our) (?:[\w']+ ){0,2}?" + _PET + r",? (?P<lower>[a-z][a-z'\-]+)\b", re.I),
]
_SUBJ = r"(?:^|\b(?:i|we)(?:'ve| have)? )"  # "i live in", "we've lived in", or a sentence that starts with the verb ("live in Seoul rn")
_ON_THE_WAY = r"(?:[^.,!?;]{0,25}? )?"  # "grew up on a farm in Iowa", "moved into a new place in Brooklyn"
HOME_PATTERNS = [
    (re.compile(_SUBJ + r"(?:now |currently |still |always |just )?(?:live|lived|living) (?:now |here )?in " + _PLACE, re.I), "lives in"),
    (re.compile(r"\b(?:i'm|i am|im|we're|we are) (?:now |currently )?(?:living|based|staying|settled) (?:in|out of) " + _PLACE, re.I), "lives in"),
    (re.compile(r"\bmy (?:apartment|flat|house|home|place|farm) is (?:in|near|outside) " + _PLACE, re.I), "lives in"),
    (re.compile(r"\b(?:i|we) (?:have|own|rent) an? (?:\w+ )?(?:farm|house|cabin|flat|apartment|place|cottage|ranch|home) "
                r"(?:in|near|outside) " + _PLACE, re.I), "lives in"),
    (re.compile(r"\bmy (?:family|parents|folks|mum|mom|dad|kids|grandparents) (?:lives?|are|is) (?:in|back in|over in) " + _PLACE, re.I),
     "family lives in"),
    (re.compile(r"\bhome (?:for me |for us )?is " + _PLACE, re.I), "lives in"),
    (re.compile(_SUBJ + r"(?:just |recently |finally )?(?:moved|relocated) (?:to|over to) " + _PLACE, re.I), "moved to"),
    (re.compile(r"\b(?:i'm|i am|im|we're|we are) (?:finally |soon )?(?:moving|relocating) (?:to|over to) " + _PLACE, re.I), "is moving to"),
    (re.compile(_SUBJ + r"(?:now |currently |still )?(?:live|lived|living) (?:on|in|at) [^.,!?;]{0,25}?(?:just )?(?:outside(?: of)?|near|close to) "
                + _PLACE, re.I), "lives near"),
    (re.compile(_SUBJ + r"(?:just |recently |finally )?moved (?:into|in) " + _ON_THE_WAY + r"in " + _PLACE, re.I), "moved to"),
    (re.compile(r"\b(?:i'm|i am|im) (?:visiting |originally |actually |coming )?from " + _PLACE, re.I), "is from"),
    (re.compile(_SUBJ + r"(?:originally )?(?:come|came) from " + _PLACE, re.I), "is from"),
    (re.compile(r"(?:^|\b(?:i|we) (?:was|were) )born (?:and (?:raised|bred) )?" + r"in " + _PLACE, re.I), "is from"),
    (re.compile(_SUBJ + r"(?:was |were )?(?:grew up|raised)\b" + _ON_THE_WAY + r"in " + _PLACE, re.I), "grew up in"),
    (re.compile(r"\b(?:my )?home ?town(?:'s| is) " + _PLACE, re.I), "is from"),
    (re.compile(_SUBJ + r"(?:just |recently )?retired (?:to|in) " + _PLACE, re.I), "moved to"),
    (re.compile(r"\b(?i:i'm|i am|im) (?i:an?) (?P<place>[A-Z][a-z]+(?: [A-Z][a-z]+)?) (?:girl|boy|guy|man|woman|lad|lass|native|local|kid)\b"),
     "is from"),
]
_FAV = r"(?:favou?rite|fav|fave|go-to|all-time favou?rite)"
LIKE_PATTERNS = [
    re.compile(r"\b(?:my |^)(?:very |absolute )?" + _FAV + r" (?P<what>[a-z]+(?: [a-z]+)?) (?:is|are|has to be|would be|=) (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?:my |^)(?:very |absolute )?" + _FAV + r" (?P<what>[a-z]+(?: [a-z]+)?) ?[:=\-]+ ?(?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?i:i|we) (?i:support|follow|cheer for|root for) (?P<value>[A-Z][^.,!?;]*)"),
    re.compile(r"\b(?:i|we) (?:really |just |absolutely |totally |do |still )?(?:love|like|enjoy|adore|prefer|dig|fancy) (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\b(?:i'm|i am|im|i've been|ive been|i have been) (?:really |so |totally |completely )?(?:into|crazy about|mad about|obsessed with|hooked on|"
               r"(?:a |an )?(?:big |huge |massive |total |great )?(?:fan|lover) of|passionate about|addicted to) (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\bi (?:can't|cannot|cant) get enough of (?P<value>[^.,!?;]+)", re.I),
    re.compile(r"\bnothing beats (?P<value>[^.,!?;]+?)(?: for me)?\s*$", re.I),
    re.compile(r"\b(?P<value>[A-Za-z][^.,!?;]*?) (?:is|are) my (?:very |absolute |all-time )?" + _FAV + r"(?: (?P<what>[a-z]+))?\b", re.I),
]
JOB_PATTERNS = [
    re.compile(r"\bi work (?:\w+ )?(?:(?:in|at|for) [^.,!?;]{1,30}? )?as (?:a |an )?(?P<job>[a-z]+(?: [a-z]+)?)", re.I),
    re.compile(r"\bmy (?:job|profession|occupation|trade) is (?:a |an |being a |being an )?(?P<job>[a-z]+(?: [a-z]+)?)", re.I),
    re.compile(r"\b(?:i'm|i am|im) (?:a|an) (?P<job>[a-z]+(?: [a-z]+)?)\b", re.I),
    re.compile(r"(?:^|\bi(?:'ve| have) )been (?:a|an) (?P<job>[a-z]+(?: [a-z]+)?) for\b", re.I),
    re.compile(r"\bi (?:was|used to be|worked as) (?:a|an) (?P<job>[a-z]+(?: [a-z]+)?)", re.I),
    re.compile(r"^(?:an? )?(?P<job>[a-z]+(?: [a-z]+)?) here\b", re.I),
    re.compile(r"\b(?:i'm|i am|im) (?P<job>[a-z]+)\b(?! (?:to|of|from|in|at|with|for|about|that|than|you|it)\b)", re.I),
]
JOB_MODIFIERS = frozenset("retired former ex freelance senior junior trainee qualified certified professional full-time "
                          "part-time self-employed head chief assistant volunteer".split())
WORK_VERB = re.compile(
    r"\bi (?P<job>(?:teach|drive|fix|repair|build|design|sell|deliver|program|code|manage|run|clean|cut|translate|coach|"
    r"train|treat|install|paint|nurse|farm|write|edit|develop|test|inspect|guard|fly) [a-z]+(?: [a-z]+)?)"
    r"(?= for a living| for work| for the (?!first|last|next)| for an?\b(?! while| bit| change)| at an?\b| at the\b| in an?\b| professionally)", re.I)
JOB_HEADS = frozenset("chef cook nurse pilot clerk guard judge coach vet model agent officer tech aide surgeon medic "
                      "carer chemist dentist barista architect mechanic electrician plumber pharmacist".split())
NOT_PET_NAMES = frozenset("is was who that and but called named him her it them my our the a an this he she they i himself herself "
                          "itself themselves".split())
NOT_JOBS = frozenset("big fan bit little lot huge real good bad new old very total person human girl boy guy man woman kid "
                     "robot friend fan mom dad mother father parent grandma grandpa beginner natural night morning early "
                     "regular hard much long well fast often usual".split())


@lru_cache(maxsize=1)
def word_list() -> frozenset[str]:
    """The whole-word entries of MiniLM's (BERT's uncased) WordPiece vocabulary: ordinary English words."""
    from irobotics.agents.chitchat.encoder import known_words

    return known_words()


@lru_cache(maxsize=4)
def lemmas(pos: str) -> frozenset[str]:
    """The one-word lemmas of one part of speech (noun, verb, adj, adv) of WordNet 3.0 (Debian ``wordnet-base``:
    /usr/share/wordnet/index.POS); empty when WordNet is missing."""
    from pathlib import Path

    f = Path("/usr/share/wordnet") / f"index.{pos}"
    if not f.is_file():
        return frozenset()
    first = (line.split(" ", 1)[0] for line in f.read_text(encoding="utf-8").splitlines() if line and not line.startswith(" "))
    return frozenset(w for w in first if "_" not in w)


@lru_cache(maxsize=1)
def dictionary_words() -> frozenset[str]:
    """The one-word lemmas of WordNet 3.0 (80,000-odd words): "thanks" and "evening" are in it, "Sven" and "Ngozi"
    are not. The word list of :func:`word_list` when WordNet is missing."""
    out = frozenset().union(*(lemmas(pos) for pos in ("noun", "verb", "adj", "adv")))
    return out or word_list()


def _job_noun(word: str) -> bool:
    """A word that names a job: "electrician", "farmer", "chef" (a WordNet noun that is no adjective or verb, with an
    agent ending, or one of :data:`JOB_HEADS`)."""
    w = word.lower()
    return w in JOB_HEADS or (w.endswith(("er", "or", "ist", "ian", "ant", "ent", "eer", "man", "woman")) and w in lemmas("noun")
                              and w not in lemmas("adj") and w not in lemmas("verb") and w not in NOT_JOBS)


TEXTING = {"u": "you", "ur": "your", "r": "are", "ya": "you", "whats": "what's", "wheres": "where's", "whos": "who's",
           "whered": "where'd", "dont": "don't", "cant": "can't", "ive": "i've", "thats": "that's", "hows": "how's",
           "didnt": "didn't", "doesnt": "doesn't", "isnt": "isn't", "wats": "what's", "wat": "what", "plz": "please", "pls": "please"}
_LEAD = re.compile(r"^(?:(?:anyway|anyways|so|and|ok|okay|well|alright|now|then|oh|um|hey|right|quiz time|quick test|last question|"
                   r"one more thing|by the way|btw)\b[,:!.]?\s+)+", re.I)


def normalize(text: str) -> str:
    """Texting spellings written out ("do u remember" -> "do you remember", "whats" -> "what's"); case is kept."""
    return re.sub(r"\b[a-z]+\b", lambda m: TEXTING.get(m.group(0), m.group(0)), text)


def _common(word: str) -> bool:
    """An ordinary English word (a WordNet lemma, or an inflected word of the tokenizer's list), not a name."""
    w = word.lower()
    stems = {w}  # and the stem of an inflected word: barks, barked, loving, tries
    for suffix, ends in (("ies", ("y",)), ("es", ("", "e")), ("s", ("",)), ("ed", ("", "e")), ("ing", ("", "e"))):
        if w.endswith(suffix) and len(w) - len(suffix) >= 3:
            stems |= {w[: -len(suffix)] + e for e in ends}
    return w in NOT_NAMES or bool(stems & dictionary_words()) or w in word_list() and w.endswith(("ing", "ed", "s", "ly", "er", "est"))


def reflect(text: str) -> str:
    """The person's words said back to them: "i love my dog" -> "you love your dog"."""
    out = []
    prev = ""
    for tok in re.findall(r"[A-Za-z'][A-Za-z'\-]*|[^A-Za-z'\s]+", text):
        low = tok.lower()
        if low == "was" and prev not in ("i", "we"):
            out.append(tok)  # "the view was incredible" stays; "i was tired" -> "you were tired"
        else:
            out.append(REFLECT.get(low, tok) if low in REFLECT else tok)
        prev = low
    s = " ".join(out)
    s = re.sub(r" ([,.!?;:])", r"\1", s)
    return re.sub(r"\byou is\b", "you are", s)


def words(text: str) -> set[str]:
    return {w.lower().strip("'") for w in _WORD.findall(text)}


_STOP = frozenset("i me my mine we our you your a an the is are am was were do does did what which where who how "
                  "remember recall know tell say said told again still can could please of to in at for on and or "
                  "that this it s m re ve i'm im it's what's whats about mention mentioned so ok okay just".split())


def _clean_value(v: str) -> str:
    v = re.sub(r"\s+", " ", v).strip(" .,!?;'\"")
    v = re.split(r"\b(?:because|but|and i|since|so|when|although|though|if|these days|nowadays|right now|last|next|this|lol|haha|tbh|lately|"
                 r"recently|at the moment|rn|atm|now|for now|originally|actually|though|too)\b", v)[0]
    return v.strip()


def _ordinary(token: str) -> bool:
    """An ordinary word or number ("tired", "eighty-two"), not a name."""
    parts = [p for p in token.lower().split("-") if p]
    return bool(parts) and all(p in NUMBER_WORDS or p in NOT_NAMES or p.isdigit() for p in parts) or (
        "-" in token and token.islower() and all(p in word_list() for p in parts))


def _species(kind: str) -> str:
    return KIND_SPECIES.get(kind.lower().rstrip("s"), KIND_SPECIES.get(kind.lower(), kind.lower()))


@dataclass
class Fact:
    slot: str  # name, pet, home, likes, job, or note
    value: str
    said: str  # the person's sentence, reflected ("you love blues music")
    key: str = ""  # pet kind, favourite category, home relation
    strength: int = 2  # names: how plainly it was given (NAME_PATTERNS)


@dataclass
class SessionMemory:
    """The facts of one conversation (see the module docstring); ``observe`` every utterance of the person."""

    facts: list[Fact] = field(default_factory=list)
    limit: int = 64
    heard: int = 0  # utterances observed
    utterances: list[str] = field(default_factory=list)  # the last ``limit`` of them, as heard (the reader's input)

    def get(self, slot: str) -> list[Fact]:
        return [f for f in self.facts if f.slot == slot]

    @property
    def name(self) -> str | None:
        names = self.get("name")
        return names[-1].value if names else None

    def _add(self, fact: Fact) -> None:
        if fact.slot == "name" and any(f.strength > fact.strength and f.key == fact.key for f in self.get("name")):
            return  # "it's tan-dee-weh" does not replace "my name is Thandiwe"
        same = {"pet": lambda f: f.value.lower() == fact.value.lower(), "likes": lambda f: f.value.lower() == fact.value.lower(),
                "note": lambda f: False}.get(fact.slot, lambda f: f.key == fact.key)
        self.facts = [f for f in self.facts if not (f.slot == fact.slot and same(f))] + [fact]
        del self.facts[:-self.limit]

    # -- reading what the person says ------------------------------------------------------------
    def observe(self, text: str) -> list[Fact]:
        """Store the facts ``text`` gives (a question gives none); return them."""
        found: list[Fact] = []
        text = normalize(text)
        self.utterances = [*self.utterances, text][-self.limit:]
        for sentence in [s for s in _SENT.split(text) if s and s.strip()]:
            s = sentence.strip()
            if s.endswith("?") or re.match(r"^(what|which|where|who|how|why|when|do|does|did|can|could|are|is|will|would)\b", s, re.I):
                continue
            facts = self._facts_of(s)
            bare = s.strip(" .!,")
            if not facts and self.heard < 2 and not self.get("name") and re.fullmatch(r"[A-Z][a-z'\-]+", bare) and \
                    bare.lower() not in dictionary_words() and bare.lower() not in NOT_NAMES:
                facts = [Fact("name", bare, reflect(s), strength=0)]  # "Evening. Sven. Just got back from a walk."
            if not facts and words(s) & {p.value.lower() for p in self.get("pet")}:
                facts = [Fact("note", s, reflect(s))]  # "Pepper is the naughty one"
            found += facts
        if not any(f.slot == "pet" for f in found):
            found += self._introduced_pet(text)
        self.heard += 1
        for f in found:
            self._add(f)
        return found

    @staticmethod
    def _introduced_pet(text: str) -> list[Fact]:
        """A pet introduced in one sentence and named in another: "say hi to Biscuit! he's my golden retriever"."""
        kind = re.search(r"\b(?:he's|she's|it's|he is|she is|it is|is) (?:my|our) (?:[\w']+ ){0,2}?" + _PET + r"\b", text, re.I)
        named = re.search(r"\b(?:say hi to|say hello to|meet|this is|here's|here is) " + _PET_NAME + r"\b", text)
        if not (kind and named):
            kind = re.search(r"\b(?:i|we)(?: have|'ve got| have got| got| own| adopted| rescued| keep| am having|'m having)(?: a| an| two| three| some)? "
                             r"(?:[\w']+ ){0,2}?" + _PET + r"\b", text, re.I)
            named = re.search(r"\b(?i:his|her|its|their|the) names? (?:is|are|'s) " + _PET_NAME + r"\b", text) or \
                re.search(r"\b(?i:the) (?:\w+ )?(?:one|girl|boy)(?:'s| is) " + _PET_NAME + r"\b", text)  # "the bossy one is Henrietta"
        if kind and named and named.group("name").split()[0] not in ("I", "My", "Our"):
            return [Fact("pet", named.group("name"), reflect(text), key=kind.group("kind").lower())]
        return []

    def _names_of(self, s: str, said: str) -> list[Fact]:
        """The names ``s`` gives: the first pattern's, and a name the person is called by where it differs from it
        ("i go by Lulu, my real name is Lourdes")."""
        out: list[Fact] = []
        for pattern, strength in NAME_PATTERNS:
            m = pattern.search(s)
            if not m:
                continue
            name = m.group("name").strip()
            first = name.split()[0]
            if first.lower() in NOT_NAMES or _ordinary(first):
                continue
            if strength < 2 and not (first[0].isupper() or not _common(first)):
                continue
            if strength < 2 and first.lower() in word_list() and first.lower().endswith(("ish", "ese", "ian")):
                continue  # "i'm Spanish"
            if strength < 2 and m.start("name") == 0 and (_job_noun(first) or first.lower() in lemmas("adj") | lemmas("verb") | lemmas("adv")):
                continue  # "Architect here": a sentence's first word, capitalised as every first word is
            second = name.split()[1] if " " in name else ""
            if second and (second.lower() in NOT_NAMES | {"and", "but", "or", "too", "by", "from"} or second == "I"):
                name = first
            if re.match(r"^(?:mr|mrs|ms|dr|miss)\b", name, re.I):
                name = " ".join(w.capitalize() if w.islower() else w for w in name.split())
            else:
                name = " ".join(w[:1].upper() + w[1:] for w in name.split())
            called = bool(re.search(r"\bcalls? me\b|\bgo by\b", m.group(0), re.I))
            fact = Fact("name", name, said, key="called" if called else "", strength=strength)
            if not out:
                out.append(fact)
            elif called and out[0].key != "called" and fact.value.lower() != out[0].value.lower():
                return [fact, out[0]]  # the given name last: "what's my name?" gets it, "what do i go by?" the other
        return out

    def _pets_of(self, s: str, said: str) -> list[Fact]:
        """Every pet the sentence names ("our dog's name is Rocco and the cat is Miso")."""
        out: list[Fact] = []
        for pattern in PET_PATTERNS:
            for m in pattern.finditer(s):
                if "lower" in m.groupdict():
                    low = m.group("lower")
                    if _common(low) and not (re.match(r" (?:is|was|has|keeps|just|won|loves)\b", s[m.end():], re.I)
                                             and low.lower() not in lemmas("verb") | lemmas("adv") | NOT_PET_NAMES):
                        continue  # "my dog barks", "my cat is" (but "my dog rocky is barking")
                    kind, name, start = m.group("kind").lower(), m.group("lower"), m.start("lower")
                else:
                    kind, name, start = m.group("kind").lower(), m.group("name"), m.start("name")
                names = [n for n in re.split(r",? and |, ", name) if n]
                if not names or names[0].lower() in NOT_PET_NAMES or kind in names[0].lower():
                    continue
                if start == 0 and m.start("kind") > start and not re.search(r" (?:is|'s) ", m.group(0)) and _common(names[0]):
                    continue  # "Yesterday the dog barked"
                out += [Fact("pet", n[:1].upper() + n[1:], said, key=kind) for n in names
                        if n.lower() not in {f.value.lower() for f in out}]
        return out

    def _facts_of(self, s: str) -> list[Fact]:
        out: list[Fact] = []
        said = reflect(s)
        pets = self._pets_of(s, said)
        out += [n for n in self._names_of(s, said) if not any(p.value == n.value for p in pets)]
        out += pets
        homes = []
        for pattern, relation in HOME_PATTERNS:
            m = pattern.search(s)
            if m:
                place = _clean_value(m.group("place"))
                place = " ".join(w for w in place.split() if w.lower() not in PLACE_STOP) if place and place.lower().split()[0] in PLACE_STOP else place
                if place and place.lower() not in ("here", "there", "home", "the city", "town") and not _ordinary(place.split()[0]):
                    place = " ".join(w[:1].upper() + w[1:] for w in place.split())
                    homes.append(Fact("home", place, said, key=relation))
        out += homes
        for pattern in LIKE_PATTERNS:
            m = pattern.search(s)
            if m:
                value = _clean_value(m.group("value"))
                what = (m.groupdict().get("what") or "").lower()
                if value and not re.match(r"^(you|yours|it|that|this|to (be|do|go)|being|them|him|her|living)\b", value, re.I) and len(value.split()) <= 8 \
                        and not words(value) & {"it", "them", "that", "this", "those", "these"}:
                    out.append(Fact("likes", value, said, key=what))
                break
        for pattern in JOB_PATTERNS:
            m = pattern.search(s)
            if m:
                if m.group("job")[:1].isupper() and m.start("job") > 0 or any(h.value.lower() in m.group("job").lower() for h in homes):
                    continue  # "i'm a Melbourne girl" is a home
                job = m.group("job").lower().split()
                if pattern in JOB_PATTERNS[-2:] and not all(_job_noun(w) for w in job[-1:]):
                    continue  # "i'm electrician" is a job, "i'm hungry" and "Tired here" are not
                if job and job[0] in JOB_MODIFIERS:  # "a retired firefighter"
                    rest = s[m.end("job"):].split()
                    job = job[1:] + rest[:1] if rest and re.fullmatch(r"[a-z]+", rest[0]) and rest[0] in word_list() else job[1:]
                if job and job[0] not in NOT_JOBS and not (len(job) > 1 and job[1] in ("of", "fan", "bit")):
                    agent_noun = len(job) > 1 and (job[1].endswith(("er", "or", "ist", "ian", "ant", "ent", "eer", "man", "woman"))
                                                   or job[1] in JOB_HEADS)
                    job = job if len(job) == 1 or job[1] not in word_list() or agent_noun else job[:1]
                    if job[0].endswith(("ed", "ing", "ly")) or job[0] in word_list() and job[0] in NOT_NAMES:
                        continue
                    out.append(Fact("job", " ".join(job), said))
                    break
        if not any(f.slot == "job" for f in out):
            m = WORK_VERB.search(s)
            if m:
                out.append(Fact("job", m.group("job").lower(), said, key="does"))  # "i drive buses for the city"
        if not out and re.search(r"\b(i|i'm|im|my|mine|we|our)\b", s, re.I) and len(words(s) - _STOP) >= 1:
            out.append(Fact("note", s, said))
        return out

    # -- answering a question about the person ---------------------------------------------------
    def is_recall(self, text: str) -> bool:
        """Is ``text`` (its last sentence) a question about what the person said of themselves? Either a recall
        question (:data:`_RECALL`), or a question about the person that names a slot they have told about
        ("where's our farm?" after "we have a farm in Saskatchewan")."""
        text = normalize(text)
        parts = [x for x in re.split(r"(?<=[.!])\s+", text.strip()) if x]
        t = _LEAD.sub("", parts[-1] if parts else text.strip()) or text.strip()
        clause = t.rsplit(", ", 1)[-1]
        if clause != t and not _ASKS.match(t) and _ASKS.match(clause) and _FIRST.search(clause):
            t = clause  # "I want to tell my grandma, remind me of my horse's name"
        if len(t.split()) <= 5 and not _FIRST.search(t) and len(parts) > 1 and _FIRST.search(text) and re.search(r"\bagain\b", t, re.I):
            t = text  # "You would if you lived where I'm from. Where's that again?"
        if _CHALLENGE.search(t):
            return True
        if not (t.endswith("?") or _ASKS.match(t)) or _ADVICE.search(t) or _NOT_RECALL.search(t):
            return False
        if t.endswith("?") and len(t.split()) <= 6 and re.match(r"^(?:my|our)\b", t, re.I) and \
                any(cue.search(t) and self.get(slot) for slot, cue in RECALL_CUES.items()):
            return True  # "Quiz: my line of work?"
        if t.endswith("?") and _FIRST.search(t) and re.search(r"\bnames?\b", t, re.I) and \
                (self.get("name") or (self.get("pet") and RECALL_CUES["pet"].search(t))):
            return True  # "quick one, my cat's name, what is it?"
        if self.get("pet") and (_PRONOUN_NAME.search(t) or re.search(r"\bthe (?:\w+ )?(" + _KINDS + r")(?:s|es|'s|s')?\b", t, re.I)):
            return True  # "what's his name?" / "what's the tortoise called?" after a pet was named
        told = [f for f in self.facts if f.slot != "note"]
        asked = words(t) - _STOP
        if re.match(r"^(who|what|which|where|whose)\b", t, re.I) and any(len(asked & (words(f.said) - _STOP)) >= 2 for f in told):
            return True  # "who's sleeping on the couch?" after "my old cat, Whiskers, is sleeping on the couch"
        if not _FIRST.search(t):
            return False
        if not _ASKS.match(t):
            return bool(_RECALL.search(t))
        return bool(_RECALL.search(t)) or any(cue.search(t) and self.get(slot) for slot, cue in RECALL_CUES.items()) or \
            any(f.key and f.key in asked for f in told)  # "what snack do i go for?" after "my go-to snack is popcorn"

    def recall(self, text: str, reader=None, sure: float = READER_SURE) -> tuple[str, Fact | None] | None:
        """``(answer, fact)`` for a question about the person (``fact`` None: they have not said), None otherwise.

        The rules answer first. Where they find no fact -- they do not hear a question about the person, or have no
        fact for it -- a ``reader`` (:class:`irobotics.agents.memory_reader.model.MemoryReader`) decides: its asker
        whether ``text`` asks for a fact and which (among the slots the cue words name, if any), its tagger the value
        in the earlier utterances, taken when at least ``sure`` probable. A question the rules do not hear counts
        when it has a first-person word (or names an animal of the kind the person spoke of: "what's the kitten's
        name?"), is not one the rules rule out (advice, "do you like...") and the asker
        says so; for a first-person question the asker doubts (``none`` under 0.9) the value must be at least
        ``2 * sure`` probable."""
        ruled = self._recall_by_rules(text)
        if reader is None or (ruled is not None and ruled[1] is not None):
            return ruled
        heard = normalize(text)
        t = heard.strip()
        first_question = bool(_FIRST.search(t)) and (t.endswith("?") or bool(_ASKS.match(t)) or bool(_WH.search(t)))
        earlier = self.utterances[:-1] if self.utterances and self.utterances[-1] == heard else self.utterances
        kind = RECALL_CUES["pet"].search(t)
        pet_told = kind is not None and any((m := RECALL_CUES["pet"].search(u)) and _species(m.group(1)) == _species(kind.group(1))
                                            for u in earlier)
        ruled_out = _ADVICE.search(t) or _NOT_RECALL.search(t) or not (_FIRST.search(t) or pet_told)
        if ruled is None and ruled_out:
            return None
        p = reader.ask([text])[0]
        if ruled is None and not (p[0] < 0.5 or first_question and p[0] < 0.9):
            return None
        need = sure if ruled is not None or p[0] < 0.5 else 2 * sure  # a doubtful question needs a plainer fact
        slots = [s for s, cue in RECALL_CUES.items() if cue.search(heard)] or [s for s in reader.labels if s != "none"]
        slot = max(slots, key=lambda s: p[reader.labels.index(s)])
        found = reader.find(earlier, slot) if earlier else None
        if found is None or found[1] < need:
            return ruled
        value, _, j = found
        fact = Fact(slot, value[:1].upper() + value[1:] if slot in ("name", "pet", "home") else value, reflect(earlier[j]))
        return _answer(fact, heard), fact

    def _recall_by_rules(self, text: str) -> tuple[str, Fact | None] | None:
        if not self.is_recall(text):
            return None
        text = normalize(text)
        pet_cue = RECALL_CUES["pet"].search(text)
        cued = [s for s, cue in RECALL_CUES.items() if cue.search(text)]
        slot = next((s for s in cued if self.get(s)), cued[0] if cued else None)  # the slot the person has told about
        q = words(text) - _STOP
        pets = self.get("pet")
        if pet_cue or (pets and _PRONOUN_NAME.search(text)):
            kind = pet_cue.group(1).lower() if pet_cue else "pet"
            match = [f for f in pets if kind == "pet" or _species(f.key) == _species(kind) or kind in f.key or f.key in kind]
            match = match or ([pets[-1]] if pets and (kind == "pet" or not pet_cue) else [])
            if match:
                last = match[-1]
                named = [f for f in match if f.key == last.key]
                if len(named) > 1:
                    kinds = {k + e for k in (kind, last.key) for e in ("", "s", "es", "'s")}
                    said = [f for f in named if (q - kinds) & words(f.said)]
                    noted = [x for x in self.get("note") if (q - kinds) & words(x.said)]
                    if noted and not said:
                        return f"You told me {_said(noted[-1])}.", noted[-1]
                    return f"Your {last.key}s are called {', '.join(x.value for x in named[:-1])} and {last.value}.", last
                return f"Your {last.key} is called {last.value}.", last
            if not pets:
                return "I don't think you've told me about a pet yet. What's its name?", None
        if slot == "name":
            f = self.get("name")
            if f:
                if re.search(r"\bcall(ed)?\b|\bgo by\b", text, re.I) and not re.search(r"\b(real|full|actual) name\b", text, re.I):
                    f = [x for x in f if x.key == "called"] or f
                elif re.search(r"\b(real|full|actual) name\b", text, re.I):
                    f = [x for x in f if x.key != "called"] or f
                return f"Your name is {f[-1].value}.", f[-1]
            return "I don't think you've told me your name yet. What is it?", None
        if slot == "job":
            f = self.get("job")
            if f:
                if f[-1].key == "does":
                    return f"You told me {_said(f[-1])}.", f[-1]
                return f"You told me you're {'an' if f[-1].value[0] in 'aeiou' else 'a'} {f[-1].value}.", f[-1]
        if slot == "home":
            f = self.get("home")
            if f:
                want = "is from" if re.search(r"\b(from|born)\b", text, re.I) else "grew up in" if "grew up" in text.lower() else None
                pick = [x for x in f if x.key == want] or f
                return f"You told me {_said(pick[-1])}.", pick[-1]
        if slot == "likes" or slot is None:
            f = self.get("likes")
            best = max(f, key=lambda x: (len(q & (words(x.said) | {x.key})), f.index(x)), default=None)
            if best is not None and (slot == "likes" or q & words(best.said)):
                return f"You told me {_said(best)}.", best
        notes = [x for x in self.facts if x.slot in ("note", "likes", "job", "home", "pet")]
        best = max(notes, key=lambda x: (len(q & words(x.said)), notes.index(x)), default=None)
        if best is not None and (q & words(best.said) or (not q - {"again", "say", "said"} and slot is None)):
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
        if fact.slot == "job" and fact.key == "does":
            return "That sounds like interesting work. Do you enjoy it?"
        if fact.slot == "job":
            return f"Being {'an' if fact.value[0] in 'aeiou' else 'a'} {fact.value} sounds interesting. Do you enjoy it?"
        return None


def _answer(fact: Fact, question: str) -> str:
    """The reply that gives back a fact the reader found."""
    v = fact.value
    if fact.slot == "name":
        return f"Your name is {v}."
    if fact.slot == "pet":
        m = RECALL_CUES["pet"].search(question)
        return f"Your {m.group(1).lower() if m else 'pet'} is called {v}."
    if fact.slot == "home":
        if re.search(r"\b(from|born)\b", question, re.I):
            return f"You told me you're from {v}."
        return f"You told me you grew up in {v}." if "grew up" in question.lower() else f"You told me you live in {v}."
    if fact.slot == "likes":
        return f"You told me you like {v}."
    return f"You told me you're {'an' if v[:1].lower() in 'aeiou' else 'a'} {v}."


def _said(f: Fact) -> str:
    """What the person said, in the second person, with the remembered value written as it was stored
    ("you live in Durban", not "durban")."""
    return re.sub(re.escape(f.value), lambda _: f.value, f.said, flags=re.I) if f.value else f.said
