"""The dialogue system's parts without the trained models: session memory, persona data, style edits, the input
guard and the rating arithmetic (worked examples and invariants)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from irobotics.dialogue.chat import GUARD_NO_LETTERS, GUARD_NONSENSE, GUARD_NOT_ENGLISH, guard, reflection, tense
from irobotics.dialogue.memory import SessionMemory, reflect
from irobotics.dialogue.persona import PLACEHOLDERS, fill, load_intents
from irobotics.dialogue.ratings import agreement, blind_batches, group_table, item_key, load_ratings, read_batch_ratings, ssa
from irobotics.dialogue.style import EDITS, StyleEditor, candidates
from irobotics.errors import DataError


# -- memory ----------------------------------------------------------------------------------------
def told(*turns: str) -> SessionMemory:
    m = SessionMemory()
    for t in turns:
        m.observe(t)
    return m


@pytest.mark.parametrize("turns, question, expected", [
    (["my name is zanele"], "what is my name?", "Zanele"),
    (["hi, I'm Tomasz", "what time is it?"], "do you remember my name?", "Tomasz"),
    (["you can call me Bea", "thanks"], "what should you call me?", "Bea"),
    (["Wen here, hello"], "who am i?", "Wen"),
    (["i have a dog called rex"], "what's my dog's name?", "Rex"),
    (["i've got two cats, Salt and Pepper"], "what are my cats called?", "Pepper"),
    (["our tortoise Shelly is 40"], "remind me, what's our tortoise called?", "Shelly"),
    (["i live in Lisbon"], "where do i live?", "Lisbon"),
    (["i grew up in Krakow but now i live in Dublin"], "where do i live now?", "Dublin"),
    (["i moved to Osaka last year"], "do you remember which city i moved to?", "Osaka"),
    (["i really like hiking"], "what do i like doing?", "hiking"),
    (["my favourite food is ramen"], "what's my favourite food?", "ramen"),
    (["i work as a nurse", "it's tiring"], "what do i do for work?", "nurse"),
    (["i'm a teacher"], "what's my job?", "teacher"),
    (["you can call me Rosa", "i'm eighty-two years old!"], "do you remember my name?", "Rosa"),
    (["i go by Sam", "ok"], "what name do i go by?", "Sam"),
    (["Evening. Sven. Just got back from a walk."], "you remember my name, right?", "Sven"),
    (["people call me Jo", "my full name is Johanna"], "what do people call me?", "Jo"),
    (["people call me Jo", "my full name is Johanna"], "what's my full name?", "Johanna"),
    (["meet Waffles, my corgi", "he's asleep"], "what's his name?", "Waffles"),
    (["i have two cats, Salt and Pepper", "Pepper is the naughty one"], "which of my cats is the naughty one?", "Pepper is"),
    (["say hi to Biscuit! he's my golden retriever"], "what's the name of my dog?", "Biscuit"),
    (["Our dog's name is Rocco and the cat is Miso"], "what is the cat called?", "Miso"),
    (["my goldfish is named Sushi lol"], "what's my fish called?", "Sushi"),
    (["born and raised in Nairobi!"], "what city am i from?", "Nairobi"),
    (["we have a farm in Saskatchewan"], "where's our farm?", "Saskatchewan"),
    (["nothing beats a cup of mint tea for me"], "what's my favourite drink?", "mint tea"),
    (["i drive buses for the city"], "what's my job again?", "buses"),
    (["i'm a retired firefighter"], "what was my job?", "firefighter"),
    (["hi, my name's Aiko and i love hiking"], "what's my name?", "Your name is Aiko."),
    (["i'm from Lagos originally"], "where am i from?", "from Lagos originally"),
])
def test_memory_recalls_what_it_was_told(turns, question, expected):
    answer, fact = told(*turns).recall(question)
    assert expected.lower() in answer.lower() and fact is not None


@pytest.mark.parametrize("text", ["i'm tired", "i'm fine thanks", "i'm from the future", "i'm going home", "i'm not sure",
                                  "i'm so happy today", "i am here", "it's Monday", "i'm Spanish", "i go by bus", "this is my dog",
                                  "i'm vegan", "Thanks!", "Lol.", "i'm practicing english"])
def test_ordinary_words_are_no_names(text):
    assert SessionMemory().observe(text) == [] or all(f.slot != "name" for f in SessionMemory().observe(text))


@pytest.mark.parametrize("text", ["my dog barks a lot", "Yesterday the dog barked", "Honestly, my cat is weird", "we have a dog and a cat",
                                  "my cat named herself queen"])
def test_ordinary_words_are_no_pet_names(text):
    assert [f for f in SessionMemory().observe(text) if f.slot == "pet"] == []


def test_a_question_stores_nothing_and_an_unknown_slot_is_admitted():
    m = told("what is your name?", "do you have a dog called rex?")
    assert m.facts == []
    answer, fact = m.recall("what's my name?")
    assert fact is None and "told me your name" in answer


def test_questions_that_are_not_about_the_person_are_not_recall():
    m = told("my name is Ana")
    m.observe("i have a dog called Rex")
    m.observe("i love jazz music")
    for q in ("what should i do today?", "what is the capital of peru?", "how are you?", "can i ask you something?",
              "can you tell me a story?", "where should we go?", "who am i talking to?", "what's a good name for a dog?",
              "do you know any jazz music?", "is my dog cute?", "do you like my name?"):
        assert m.recall(q) is None, q


def test_a_newer_fact_replaces_the_older_one():
    m = told("my name is Ana", "actually, call me Annie")
    assert m.name == "Annie"


@pytest.mark.parametrize("text, expected", [("i played football yesterday", "past"), ("i'm seeing them live tomorrow", "future"),
                                            ("i play guitar", "present"), ("i'm learning piano", "present"),
                                            ("my soup is too salty", "state"), ("i don't know anybody yet", "state"),
                                            ("it's a bit cold", "state")])
def test_tense_of_a_statement(text, expected):
    assert tense(text) == expected


def test_a_state_is_never_asked_how_long_it_has_been_done():
    for seed in range(30):
        r = reflection("my soup is too salty", 0, np.random.default_rng(seed))
        assert r.startswith("Your soup is too salty?") and "doing that" not in r


def test_reflect_turns_the_pronouns_round():
    assert reflect("i love my dog") == "you love your dog"
    assert reflect("I'm a nurse and i work nights") == "you're a nurse and you work nights"
    assert reflect("i was tired but the view was incredible") == "you were tired but the view was incredible"


# -- persona ---------------------------------------------------------------------------------------
def test_the_persona_file_is_valid_and_consistent():
    facts, intents = load_intents()
    assert facts["name"] == "Iris" and len(intents) >= 150
    names = [i.name for i in intents]
    assert len(names) == len(set(names))
    examples = [e.lower() for i in intents for e in i.examples]
    assert len(examples) == len(set(examples)), "an example belongs to one intent"
    for i in intents:
        for r in i.replies:
            assert fill(r, {p: "x" for p in PLACEHOLDERS}).count("{") == 0
            # with no values given (Talk without a robot body) a placeholder gets a neutral phrase, not a hole
            bare = fill(r, {})
            assert not re.match(r"^\s*[,.;:!?]", bare) and not re.search(r"(?<!\.)\.\.(?!\.)|,\s*[.,]", bare), (i.name, bare)


def test_a_bad_persona_file_is_one_clear_error(tmp_path):
    p = tmp_path / "p.yaml"
    p.write_text("intents:\n  - name: a\n    examples: [hi]\n    replies: ['hello {user_name}']\n")
    with pytest.raises(DataError, match=r"unknown placeholder \{user_name\}"):
        load_intents(p)
    p.write_text("intents:\n  - name: a\n    examples: []\n    replies: [x]\n")
    with pytest.raises(DataError, match=r"intents\[0\] \(a\): examples"):
        load_intents(p)


# -- style -----------------------------------------------------------------------------------------
def fake_reader(texts):
    """(neg, neu, pos) from cue words: enough to check the editor's choices."""
    out = []
    for t in texts:
        low = t.lower()
        pos = sum(w in low for w in ("happy", "great", "love", "yay", "wonderful", ":)", "!"))
        neg = sum(w in low for w in ("sad", "down", "gloomy", "sigh", "grumpy", "tired", "sorry", "...", "meh"))
        v = np.array([0.2 + neg, 1.0, 0.2 + pos], float)
        out.append(v / v.sum())
    return np.array(out)


@pytest.mark.parametrize("style", ["positive", "negative"])
def test_every_edit_keeps_every_word_of_the_reply_in_order(style):
    reply = "I went to the park with my friend today."
    core = [w.strip(".!,").lower() for w in reply.split()]
    for tone in (0, 1, 2):
        for c in candidates(reply, style, tone):
            words = [w.strip(".!,:)").lower() for w in c.split()]
            it = iter(words)
            assert all(any(w == x for x in it) for w in core), c


def test_a_sad_reply_never_gets_a_cheerful_interjection():
    sad = candidates("I'm sorry to hear that.", "positive", tone=0)
    assert not any(c.startswith(("Yay", "Oh,", "Ooh", "Great")) for c in sad)
    assert any("hope things get better" in c for c in sad)


def test_a_neutral_reply_to_a_sad_person_is_comforted_not_cheered():
    ed = StyleEditor(fake_reader, choose_among=20)
    reply = "What happened?"
    heard = {ed(reply, "positive", np.random.default_rng(k)).text for k in range(40)}
    assert any(t.startswith(("Yay", "Oh,", "Ooh", "Great")) or t.endswith(("makes me happy!", "great mood today!")) for t in heard)
    sad = {ed(reply, "positive", np.random.default_rng(k), person=-1).text for k in range(40)}
    assert sad and all("what happened?" in t.lower() for t in sad)
    assert not any(t.startswith(("Yay", "Oh,", "Ooh", "Great")) or "happy" in t or "great mood" in t for t in sad), sad


def test_the_editor_reaches_the_style_or_leaves_the_reply():
    ed = StyleEditor(fake_reader)
    s = ed("The park is near the river.", "negative")
    assert s.applied and s.reason == "edited" and fake_reader([s.text])[0].argmax() == 0
    assert "The park is near the river" in s.text or "the park is near the river" in s.text
    already = StyleEditor(fake_reader, already=0.6)("I love this, it is great!", "positive")
    assert not already.applied and already.reason == "already" and already.text == "I love this, it is great!"
    with pytest.raises(ValueError, match="style"):
        ed("hi", "angry")


def test_the_editor_says_the_edit_read_most_strongly_in_the_style():
    ed = StyleEditor(fake_reader, choose_among=1)
    reply = "The park is near the river."
    s = ed(reply, "negative", np.random.default_rng(0))
    cands = candidates(reply, "negative", tone=1)[1:]
    assert s.text == cands[int(fake_reader(cands)[:, 0].argmax())]


def test_no_edit_reaches_an_impossible_style():
    ed = StyleEditor(lambda texts: np.tile([0.0, 1.0, 0.0], (len(texts), 1)))
    s = ed("Hello there.", "positive")
    assert not s.applied and s.reason == "no_edit" and s.text == "Hello there."


def test_edit_lists_name_only_known_tones():
    for style, edits in EDITS.items():
        assert all(kind in ("any", "negative", "not_negative") for _, _, kind in edits), style


# -- guard -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, reply", [("!!! ???", GUARD_NO_LETTERS), ("1234", GUARD_NO_LETTERS), ("こんにちは、元気ですか", GUARD_NOT_ENGLISH),
                                         ("qwrtzp xkcdvbnm plmokn", GUARD_NONSENSE), ("hello", None), ("lol", None), ("Zanele here", None),
                                         ("what's up?", None)])
def test_the_guard_catches_what_cannot_be_answered(text, reply):
    assert guard(text) == reply


# -- ratings ---------------------------------------------------------------------------------------
def test_ssa_worked_example_and_unsensible_means_unspecific():
    ratings = {"a": [{"sensible": 1, "specific": 1}, {"sensible": 1, "specific": 0}], "b": [{"sensible": 0, "specific": 1}]}
    out = ssa(["a", "b", "c"], ratings)
    assert out["sensible"] == pytest.approx(0.5) and out["specific"] == pytest.approx(0.25) and out["ssa"] == pytest.approx(0.375)
    assert out["rated"] == pytest.approx(2 / 3)


def test_agreement_and_kappa():
    r = {str(i): [{"sensible": a, "specific": 0}, {"sensible": b, "specific": 0}] for i, (a, b) in enumerate([(1, 1), (1, 1), (0, 0), (1, 0)])}
    out = agreement(r)
    assert out["agreement"] == pytest.approx(0.75) and out["kappa"] == pytest.approx(0.5)


def test_blind_batches_round_trip(tmp_path):
    items = [{"key": item_key(["hi"], f"reply {i}"), "context": ["hi"], "reply": f"reply {i}"} for i in range(7)]
    batches = blind_batches(items + items[:2], batches=2, seed=0)
    assert sum(len(b) for b in batches) == 7 and all("system" not in it for b in batches for it in b)
    path = tmp_path / "r.tsv"
    path.write_text("\n".join(f"{it['id']}\t1\t0\tneu" for it in batches[0]))
    got = read_batch_ratings(batches[0], path, "r1")
    assert {g["key"] for g in got} == {it["key"] for it in batches[0]} and all(g["sensible"] == 1 and g["mood"] == "neu" for g in got)
    path.write_text(f"{batches[0][0]['id']}\t1\t2\tpos")
    with pytest.raises(DataError, match="0/1"):
        read_batch_ratings(batches[0], path, "r1")
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps({"key": "k", "rater": "r", "sensible": 3, "specific": 0}) + "\n")
    with pytest.raises(DataError, match="sensible 0|1"):
        load_ratings(bad)


def test_mood_read_is_the_raters_majority():
    from irobotics.dialogue.ratings import mood_read

    r = {"a": [{"mood": "pos"}, {"mood": "pos"}], "b": [{"mood": "neg"}, {"mood": "neu"}], "c": [{"mood": "neg"}, {"mood": "neg"}]}
    assert mood_read(["a", "b", "c", "d"], r, ["positive", "negative", "positive", "negative"]) == pytest.approx(1 / 3)


def test_item_key_depends_on_context_and_reply():
    assert item_key(["a"], "b") == item_key(["a"], "b") != item_key(["a", "x"], "b") != item_key(["a"], "c")


def test_group_table_per_rule():
    r = {"a": [{"sensible": 1, "specific": 1, "mood": "pos"}] * 2, "b": [{"sensible": 0, "specific": 0, "mood": "neu"}] * 2,
         "c": [{"sensible": 1, "specific": 0, "mood": "neg"}] * 2}
    recs = [{"policy": "x", "key": "a", "style": "positive", "reply": "Yay, hi there", "raw": "hi there"},
            {"policy": "x", "key": "b", "style": "negative", "reply": "hi there", "raw": "hi there"},
            {"policy": "y", "key": "c", "style": "negative", "reply": "Sigh. hi there", "raw": "hi there"}]
    rows = {row["policy"]: row for row in group_table(recs, r, "policy")}
    assert rows["x"]["turns"] == 2 and rows["x"]["sensible"] == pytest.approx(0.5) and rows["x"]["read_as_intended"] == pytest.approx(0.5)
    assert rows["y"]["ssa"] == pytest.approx(0.5) and rows["y"]["read_as_intended"] == pytest.approx(1.0)
    assert 0 < rows["y"]["self_bleu"] < 100
