"""train.py of the social robot and of its chit-chat end to end on tiny budgets (train ends with the evaluation): every
artefact, the storyboard, resuming with a larger budget."""

from __future__ import annotations

import json

import pytest

from .conftest import run_dir_of

TINY_SOCIAL = ["experiment=social_robot_ddqn", "agent.total_frames=3200", "agent.num_envs=8", "agent.learning_starts=800",
               "agent.batch_size=64", "agent.buffer_size=5000", "agent.dev_every=1600", "agent.checkpoint_every=1600",
               "agent.dev_episodes=4", "env.episode_steps=100", "env.n_scenes=4", "eval.episodes=4", "progress=false", "num_threads=1"]
TINY_CHITCHAT = ["experiment=chitchat", "agent.steps=20", "agent.dev_every=10", "agent.save_every=10", "agent.embed=16",
                 "agent.hidden=32", "progress=false", "num_threads=1", "data.dev_pairs=50", "data.max_prompts=4",
                 "data.topic_pairs=0", "data.selection_pairs=20", "agent.max_reply_tokens=8"]


@pytest.mark.slow
def test_social_robot_train_eval_and_storyboard(cli, tmp_path):
    d = run_dir_of(cli("train.py", *TINY_SOCIAL, f"paths.run_root={tmp_path}"))
    for name in ("metrics.json", "report.md", "model_cache.json", "checkpoint/model.safetensors", "checkpoint/model_cache.json",
                 "train_state/state.json", "storyboard/index.html", "storyboard/drives_mood.png"):
        assert (d / name).is_file(), name
    m = json.loads((d / "metrics.json").read_text())
    assert set(m["rsr"]) == set(m["reward"]) == {"ddqn", "greedy", "random", "transferred"}
    for key in ("question_relevant_share", "distinct_questions_per_100_asks", "reply_style_accuracy", "reply_self_bleu"):
        assert isinstance(m[key], float), key
    assert m["held_out_scenes"] == [1_000_000, 1_000_003] and m["held_out_utterances"] == 75
    page = (d / "storyboard" / "index.html").read_text()
    assert "robot:" in page or "chit-chat:" in page
    meta = json.loads((d / "checkpoint" / "meta.json").read_text())
    assert meta["kind"] == "social_robot_ddqn" and meta["step"] == 3200
    # resume with a larger budget continues the same run
    out = run_dir_of(cli("train.py", *[a for a in TINY_SOCIAL if not a.startswith("agent.total_frames")], "agent.total_frames=4800",
                         f"paths.run_root={tmp_path}", f"resume={d}"))
    assert out == d and json.loads((d / "checkpoint" / "meta.json").read_text())["step"] == 4800


@pytest.mark.slow
def test_chitchat_train_resume_eval(cli, tmp_path):
    d = run_dir_of(cli("train.py", *TINY_CHITCHAT, f"paths.run_root={tmp_path}"))
    m = json.loads((d / "metrics.json").read_text())
    assert set(m["ssa"]) == {"seq2seq", "retrieval", "served_raw", "served"} and m["prompts"] == 4 and m["split"] == "test"
    assert json.loads((d / "checkpoint" / "meta.json").read_text())["kind"] == "chitchat"
    out = run_dir_of(cli("train.py", *[a for a in TINY_CHITCHAT if a != "agent.steps=20"], "agent.steps=30", f"paths.run_root={tmp_path}",
                         f"resume={d}"))
    assert out == d
    hist = json.loads((d / "checkpoint" / "meta.json").read_text())["training"]["history"]
    assert [h["step"] for h in hist] == [10, 20, 30]
