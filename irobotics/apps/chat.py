"""``python -m irobotics.apps.chat``: talk to the robot in a terminal (the same :class:`irobotics.apps.robot.Robot`
as the web page).

Type a line to say it in the current mode; commands: ``/chat`` and ``/qa`` switch the mode (the touch-pad
buttons), ``/listen FILE.wav`` says what the WAV file holds (speech to text, :mod:`irobotics.apps.stt`, as the
page's microphone does), ``/policy on|off`` lets the policy act between turns, ``/state`` shows drives and mood,
``/look`` turns the camera elsewhere, ``/quit`` ends. ``--say TEXT`` (repeatable) answers those lines and exits.
"""

from __future__ import annotations

import argparse
import logging
import sys

from irobotics.errors import ConfigError


def _show(turn) -> str:
    extra = f"[{turn.category}{', offline' if turn.offline else ''}]" if turn.mode == "qa" else f"[{turn.style}]"
    lines = [f"(the robot acted: {', '.join(turn.actions)})"] if turn.actions else []
    lines.append(f"robot {extra}: {turn.reply}")
    if turn.question:
        lines.append(f"robot asks: {turn.question}")
    if turn.wav:
        lines.append(f"(a tune of {len(turn.wav)} bytes; the web page plays it)")
    lines.append(f"  mood {turn.mood} (v = {turn.mood_value:.3f}); drives " +
                 ", ".join(f"{k} {v:.2f}" for k, v in turn.drives.items()))
    return "\n".join(lines)


def _listen(path: str, mode: str) -> str:
    """The transcript of the WAV file at ``path``; a ``ConfigError`` naming the file or what is wrong with it."""
    from irobotics.apps.stt import shared_transcriber

    if not path:
        raise ConfigError("/listen: name a WAV file, e.g. /listen question.wav")
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise ConfigError(f"/listen {path}: cannot read it ({exc.strerror})") from exc
    text = shared_transcriber().transcribe(data, mode).text
    if not text:
        raise ConfigError(f"/listen {path}: no words recognized")
    return text


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m irobotics.apps.chat", description=__doc__.split("\n\n")[0])
    ap.add_argument("--mode", default="chitchat", choices=["chitchat", "qa"])
    ap.add_argument("--policy", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--say", action="append", default=[], help="answer this line and exit (repeatable)")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(message)s")
    import torch

    from irobotics.apps.robot import Robot, RobotConfig

    torch.set_num_threads(1)
    robot = Robot.create(RobotConfig(policy_on=a.policy), seed=a.seed)
    mode = a.mode
    lines = a.say or None
    if lines is None:
        print(f"Talking to the robot ({mode}). /chat, /qa, /listen FILE.wav, /policy on|off, /state, /look, /quit")
    source = iter(lines) if lines is not None else iter(lambda: input("you: "), None)
    while True:
        try:
            line = next(source).strip()
        except (StopIteration, EOFError, KeyboardInterrupt):
            break
        if line in ("/quit", "/exit"):
            break
        if line in ("/chat", "/chitchat", "/qa"):
            mode = "qa" if line == "/qa" else "chitchat"
            print(f"(mode: {mode})")
            continue
        if line.startswith("/policy"):
            try:
                robot.set_policy(line.split()[-1] == "on")
            except ConfigError as exc:
                print(f"error: {exc}")
            print(f"(policy {'on' if robot.policy_on else 'off'})")
            continue
        if line == "/state":
            s = robot.state()
            print({k: v for k, v in s.items() if k != "scene"})
            continue
        if line == "/look":
            robot.look_elsewhere()
            print("(the robot looks elsewhere)")
            continue
        try:
            if line.startswith("/listen"):
                line = _listen(line[len("/listen"):].strip(), mode)
                print(f"(heard: {line})")
            print(_show(robot.say(line, mode)))
        except ConfigError as exc:
            print(f"error: {exc}", file=sys.stderr)


if __name__ == "__main__":
    main()
