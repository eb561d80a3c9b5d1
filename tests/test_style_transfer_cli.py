"""train.py / eval.py end to end for style transfer on a tiny budget, and the published checkpoints."""


import pytest
import torch

import irobotics
from irobotics.datasets.yelp import load_vendored
from tests.conftest import ROOT, run_dir_of

torch.set_num_threads(1)
TINY = ["agent.steps=4", "agent.d_model=32", "agent.layers=1", "agent.heads=2", "agent.batch_size=16", "agent.warmup=2",
        "data.max_test=8", "data.examples=2", "eval.baseline_checkpoints={}", "logger=none", "progress=false", "num_threads=1"]
PUBLISHED = {n: ROOT / "checkpoints" / n for n in ("style_transfer", "style_transfer_paper")}
PUBLISHED.update(style_judge=ROOT / "checkpoints/style_evaluators/judge", style_lm=ROOT / "checkpoints/style_evaluators/lm")


@pytest.fixture(scope="module")
def dev():
    return load_vendored()["dev"]


@pytest.mark.slow
def test_train_and_eval_cli(cli, tmp_path):
    import json

    neg, pos, ref = tmp_path / "neg.txt", tmp_path / "pos.txt", tmp_path / "ref.tsv"
    neg.write_text("the food was cold and bland .\n\nzzqx wibble !\n")
    pos.write_text("great service , friendly staff .\n")
    ref.write_text("the food was cold and bland .\tthe food was warm and tasty .\n"
                   "great service , friendly staff .\tawful service , rude staff .\n")
    proc = cli("train.py", "experiment=style_transfer", f"paths.run_root={tmp_path}/runs", *TINY)
    run = run_dir_of(proc)
    assert (run / "checkpoint" / "model.safetensors").exists() and (run / "report.md").exists()
    m = json.loads((run / "metrics.json").read_text())
    assert m["sentences"] == 16 and 0 <= m["accuracy"] <= 1 and m["self_bleu"] >= 0 and m["perplexity"] > 1
    proc = cli("eval.py", "experiment=style_transfer", f"checkpoint={run / 'checkpoint'}", f"paths.run_root={tmp_path}/runs",
               f"data.test_files=[{neg},{pos}]", f"data.reference_file={ref}", "eval.baseline_checkpoints={}", "progress=false")
    ev = run_dir_of(proc)
    m = json.loads((ev / "metrics.json").read_text())
    assert m["sentences"] == 4  # the empty line is scored too, not dropped
    assert m["models"]["style_transfer"]["bleu_sentences"] == 2 and "bleu" in m
    assert "Table IV" in (ev / "report.md").read_text()
    bad = cli("eval.py", "experiment=style_transfer", f"checkpoint={run / 'checkpoint'}", f"paths.run_root={tmp_path}/runs",
              "data.judge_checkpoint=/nonexistent/judge", check=False)
    assert bad.returncode == 2 and "judge_checkpoint" in bad.stderr
    bad = cli("eval.py", "experiment=style_transfer", "data.test_files=[only_one]", f"paths.run_root={tmp_path}/runs", check=False)
    assert bad.returncode == 2 and "data.test_files" in bad.stderr


def test_published_evaluators(dev):
    judge = irobotics.load_checkpoint(PUBLISHED["style_judge"])
    sents, labels = dev.sentences[:300] + dev.sentences[-300:], dev.labels[:300] + dev.labels[-300:]
    assert judge.accuracy(sents, labels) > 0.93
    sentences = ["the food was amazing and the staff were lovely !", "worst service ever , never again ."]
    assert judge.style_of(sentences) == ["positive", "negative"]
    lm = irobotics.load_checkpoint(PUBLISHED["style_lm"])
    assert lm.perplexity(sents) < 80
    s = "the food was great and the service was friendly ."
    n_ok, _ = lm.sentence_nll([s])
    n_bad, _ = lm.sentence_nll([" ".join(reversed(s.split()))])
    assert n_ok[0] < n_bad[0]


@pytest.mark.parametrize("name", ["style_transfer", "style_transfer_paper"])
def test_published_translators(dev, name):
    path = PUBLISHED[name]
    assert sum(f.stat().st_size for f in path.iterdir()) < 15 * 2 ** 20
    tr = irobotics.load_checkpoint(path)
    neg = dev.of_style(0)[:100]
    out = tr.transfer(neg, "positive")
    assert len(out) == len(neg) and out == tr.transfer(neg, "positive")
    assert tr.style_of(["the food was amazing and the staff were lovely !"]) == ["positive"]
    flipped = sum(s == "positive" for s in tr.style_of(out)) / len(out)
    if name == "style_transfer":
        assert flipped >= 0.8  # the stronger model flips most sentences (dev figure: see docs/STYLE_TRANSFER.md)
        same = sum(len(set(a.split()) & set(b.split())) / max(len(set(a.split())), 1) for a, b in zip(neg, out)) / len(neg)
        assert same > 0.6  # and keeps most of their words
    else:
        assert flipped > 0.3
    odd = ["", " ", "café ☕ " * 40, "zzqx"]
    assert [len(x) for x in [tr.transfer(odd, "negative")]] == [4]


def test_readme_mood_example():
    from irobotics.agents.style_transfer.mood import speak, style_for_mood
    from irobotics.envs.homeostatic.mood import mood_value

    tr = irobotics.load_checkpoint(PUBLISHED["style_transfer"])
    v = mood_value(drives=[0.9, 0.8, 0.7, 0.9, 0.6, 0.8], encouraged=0, emotion=-1, weights=[1 / 6] * 6, mu=0.3, epsilon=0.2)
    assert v > 0.44 and style_for_mood(v) == "negative"
    out = speak(tr, ["the food is delicious and the staff are friendly ."], v)
    assert tr.style_of(out) == ["negative"]
