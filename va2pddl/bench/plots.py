"""The benchmark's plots with matplotlib: time against size per configuration (log scale),
and the accuracy table (correct runs per configuration and family)."""

from __future__ import annotations

import statistics
from pathlib import Path

from .run import Row


def plot(rows: list[Row], out: Path, timeout: float) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")  # files only, no screen
    import matplotlib.pyplot as plt

    written = []
    families = [f for f in dict.fromkeys(r.family for r in rows) if f != "cases"]
    configs = list(dict.fromkeys(r.config for r in rows))
    if families:
        fig, axes = plt.subplots(1, len(families), figsize=(5 * len(families), 4), squeeze=False)
        for ax, family in zip(axes[0], families, strict=True):
            for config in configs:
                mine = sorted(
                    (r for r in rows if r.family == family and r.config == config),
                    key=lambda r: r.size,
                )
                ok = [r for r in mine if r.correct]
                bad = [r for r in mine if not r.correct]
                # several tasks of one size (the grids, by seed and flaw): their median
                sizes = sorted({r.size for r in ok})
                medians = [statistics.median(r.wall for r in ok if r.size == n) for n in sizes]
                line = ax.plot(sizes, medians, "o-", label=config)
                colour = line[0].get_color()
                # a wrong or unfinished run is drawn hollow at the time it took
                ax.plot([r.size for r in bad], [r.wall for r in bad], "x", color=colour)
            ax.axhline(timeout, color="grey", linestyle=":", linewidth=1)
            ax.set_yscale("log")
            ax.set_xscale("log")
            ax.set_title(family)
            ax.set_xlabel("size (rooms)")
            ax.set_ylabel("wall time (s), median a size; x: wrong or unfinished")
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "time_vs_size.png", dpi=110)
        plt.close(fig)
        written.append(out / "time_vs_size.png")
    all_families = list(dict.fromkeys(r.family for r in rows))
    cells = []
    for config in configs:
        line = []
        for family in all_families:
            mine = [r for r in rows if r.family == family and r.config == config]
            line.append(f"{sum(r.correct for r in mine)}/{len(mine)}")
        cells.append(line)
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(all_families), 0.6 + 0.4 * len(configs)))
    ax.axis("off")
    table = ax.table(cellText=cells, rowLabels=configs, colLabels=all_families, loc="center")
    table.scale(1, 1.4)
    ax.set_title("correct explanations (of the runs)")
    fig.tight_layout()
    fig.savefig(out / "accuracy.png", dpi=110)
    plt.close(fig)
    written.append(out / "accuracy.png")
    return written
