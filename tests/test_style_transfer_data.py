"""Yelp data, tokenization and vocabulary rules of the style-transfer system (length 15, min count 5)."""

import shutil

import pytest

from irobotics.agents.style_transfer.vocab import EOS_ID, PAD_ID, SPECIALS, UNK, UNK_ID, Vocab, tokenize
from irobotics.datasets import yelp
from irobotics.errors import DataError


def test_tokenize_lowercases_splits_and_truncates():
    assert tokenize("The Food  was GREAT !") == ["the", "food", "was", "great", "!"]
    assert tokenize("") == [] and tokenize(" \t\n ") == []
    assert tokenize("a b c d", max_tokens=2) == ["a", "b"]
    assert tokenize("café naïve") == ["café", "naïve"]  # non-ASCII kept as tokens (mapped to <unk> by the vocab)
    with pytest.raises(TypeError):
        tokenize(None)


def test_vocab_min_count_and_length_rules():
    long = " ".join(["long"] * 16)  # 16 tokens: dropped from counting (the paper's 15-word limit)
    sents = ["good food"] * 5 + ["rare food"] * 4 + [long] * 10 + [" ".join(["ok"] * 15)] * 5
    v = Vocab.build(sents, min_count=5, max_len=15)
    assert v.itos[: len(SPECIALS)] == list(SPECIALS)
    assert "good" in v and "food" in v and "ok" in v  # 5, 9 and 75 occurrences
    assert "rare" not in v  # seen 4 times < 5
    assert "long" not in v  # only in sentences over 15 tokens
    assert v.ids(["good", "rare", "café"]) == [v.stoi["good"], UNK_ID, UNK_ID]
    assert v.words([v.stoi["good"], UNK_ID, EOS_ID, v.stoi["food"]]) == ["good", UNK]  # stops at <eos>
    ids, lengths = v.batch([["good"], [], ["good", "food"]], eos=True)
    assert ids.shape == (3, 3) and lengths.tolist() == [2, 1, 3]
    assert ids[1].tolist() == [EOS_ID, PAD_ID, PAD_ID]
    assert Vocab(v.to_list()).itos == v.itos  # round trip through the checkpoint config


def test_vendored_split_sizes_and_rules():
    data = yelp.load_vendored()
    assert len(data["train"]) == 73127 + 108121 and len(data["dev"]) == 4000
    assert sum(data["dev"].labels) == 2000
    assert max(len(s.split()) for s in data["train"].sentences) <= 15


def test_checksum_failure_names_the_file(tmp_path):
    d = tmp_path / "yelp"
    shutil.copytree(yelp.DATA_DIR, d)
    (d / "sentiment.dev.1").chmod(0o644)
    with open(d / "sentiment.dev.1", "a") as f:
        f.write("tampered line\n")
    with pytest.raises(DataError, match="sentiment.dev.1"):
        yelp.load_vendored(d)
    (d / "sentiment.dev.0").unlink()
    with pytest.raises(DataError, match="sentiment.dev.0"):
        yelp.verify_checksums(d)


def test_test_files_and_references(tmp_path):
    neg, pos, ref = tmp_path / "n.txt", tmp_path / "p.txt", tmp_path / "r.tsv"
    neg.write_text("bad food .\n\nawful !\n")
    pos.write_text("great food .\n")
    ref.write_text("bad food .\tgreat food .\nbad food .\tgood food .\ngreat food .\tbad food .\n")
    c = yelp.load_test_files([str(neg), str(pos)])
    assert c.sentences == ["bad food .", "", "awful !", "great food ."] and c.labels == [0, 0, 0, 1]  # no line dropped
    assert yelp.read_references(ref) == {"bad food .": ["great food .", "good food ."], "great food .": ["bad food ."]}
    ref.write_text("no tab here\n")
    with pytest.raises(DataError, match="source<TAB>reference"):
        yelp.read_references(ref)
    with pytest.raises(DataError, match="not found"):
        yelp.load_test_files([str(tmp_path / "missing"), str(pos)])
