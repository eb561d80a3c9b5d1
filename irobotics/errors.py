"""Exceptions with messages that name the offending field or file."""


class ConfigError(ValueError):
    """An invalid configuration value; the message names the field."""


class CheckpointError(RuntimeError):
    """A missing, truncated, tampered or incompatible checkpoint."""


class DataError(RuntimeError):
    """A missing or altered data file."""


def check(condition: bool, field: str, message: str) -> None:
    """Raise :class:`ConfigError` ``"<field>: <message>"`` unless ``condition`` holds."""
    if not condition:
        raise ConfigError(f"{field}: {message}")


class DivergenceError(RuntimeError):
    """Training produced a non-finite loss, weight or gradient; the message names what, where and at which step."""


def one_line(message: object, limit: int = 400) -> str:
    """``message`` (an exception or a text) on one line: runs of white space made one space, cut at ``limit``
    characters (torch's and safetensors' errors span several lines)."""
    text = " ".join(str(message).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def machine_memory() -> int:
    """Bytes of memory this process may use: the machine's physical memory, or the cgroup limit when lower."""
    import os

    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    for limit_file in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            with open(limit_file) as f:
                text = f.read().strip()
        except OSError:
            continue
        if text.isdigit():
            total = min(total, int(text))
    return int(total)


def format_bytes(n: float) -> str:
    """``1536`` -> ``"1.5 KiB"``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.0f} B" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    raise AssertionError("unreachable")


def check_memory(parts: dict[str, tuple[float, str]], note: str = "") -> None:
    """Refuse a run whose estimated memory exceeds this machine's, before anything is allocated: ``parts`` maps a
    field to (bytes it costs, what for); the :class:`ConfigError` names the field that costs the most, with the
    estimate."""
    total = sum(b for b, _ in parts.values())
    have = machine_memory()
    if total <= have:
        return
    field, (cost, what) = max(parts.items(), key=lambda kv: kv[1][0])
    raise ConfigError(f"{field}: the run would need about {format_bytes(total)} of memory ({format_bytes(cost)} for {what}{note}), "
                      f"more than this machine's {format_bytes(have)}; lower {field}")
