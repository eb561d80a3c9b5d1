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
