"""What every evaluation's ``report.md`` is built from: markdown tables (:func:`markdown_table`), the targets
table of :func:`irobotics.evaluation.score_targets` (:func:`targets_table`), and PNG figures drawn with
:func:`figure` / :func:`line_plot` and saved by :func:`save_figure`.

    lines = [f"# {cfg.experiment}: ...", "", markdown_table(["quantity", "paper", "measured"], rows), ""]
    lines += ["## Targets", "", targets_table(score_targets(metrics, cfg.eval.targets)), ""]
    run.write_report("\n".join(lines))
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence


def _matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure(*args, **kwargs):
    """``matplotlib.pyplot.subplots`` on the non-interactive backend."""
    return _matplotlib().subplots(*args, **kwargs)


def save_figure(fig, path: str | Path) -> Path:
    """Lay out, save (PNG) and close a matplotlib figure."""
    plt = _matplotlib()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return Path(path)


def fmt(v: Any) -> str:
    """Table cell: floats with 4 decimals below 10 and 2 above, NaN as n/a."""
    if isinstance(v, float):
        if math.isnan(v):
            return "n/a"
        return f"{v:.4f}" if abs(v) < 10 else f"{v:.2f}"
    return str(v)


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def line_plot(path: Path, x: Sequence[float], series: Mapping[str, Sequence[float]], *, title: str, xlabel: str,
              ylabel: str, hlines: Mapping[str, float] | None = None) -> Path:
    fig, ax = figure(figsize=(7, 3.6), dpi=110)
    for label, ys in series.items():
        ax.plot(x[: len(ys)], ys, label=label, linewidth=1.3)
    for label, y in (hlines or {}).items():
        ax.axhline(y, linestyle="--", linewidth=1, color="grey")
        ax.text(x[0] if len(x) else 0, y, f" {label}", va="bottom", fontsize=8, color="grey")
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if len(series) > 1:
        ax.legend(fontsize=8, loc="best")
    return save_figure(fig, path)


def targets_table(rows: list[dict]) -> str:
    """The rows of :func:`irobotics.evaluation.score_targets` as a table."""
    def needs(r: dict) -> str:  # "> rsr.greedy (0.9946)" against another metric, ">= 0.9995" against a value
        return f"{r['op']} {r['against']}" + (f" ({r['threshold']:.6g})" if r["against"] != f"{r['threshold']:g}" else "")

    return markdown_table(["target", "measured", "needs", "met"],  # 6 significant digits: 0.99995 is not 1.0000
                          [[r["name"], f"{r['measured']:.6g}", needs(r), "yes" if r["met"] else "NO"] for r in rows])
