"""What every figure of the project shares (matplotlib only: no jax, so any script may use it)."""

from __future__ import annotations

import os
from typing import Any, Sequence


LEGEND_FONTSIZE = 8


def panel_grid(count: int, width: float, height: float) -> tuple[Any, list[Any]]:
    """A figure of `count` panels of width x height inches, two a row: a grid that a paper's full
    page width takes at a readable size (four in a row made a 16- to 20-inch figure). The
    spare slot of an odd count is left empty. Returns the figure and its panels in order."""
    import matplotlib.pyplot as plt

    cols = min(count, 2)
    rows = -(-count // cols)
    fig, grid = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    for spare in grid.ravel()[count:]:
        spare.remove()
    return fig, list(grid.ravel()[:count])


def save_with_legends_below(fig: Any, axes: Sequence[Any], path: str, dpi: int = 110, vector: bool = False,
                            shared: Sequence[str] = ()) -> None:
    """Lays the figure out and puts its legends below the panels, where they hide no curve, bar or
    label, then saves it with the legends inside the image and closes it. `vector`: also as a PDF
    beside it (path's name with .pdf), the copy a paper takes; for the figures of the folders that
    train.py and evaluate.py write, not for a file the user named.

    Panels whose labelled artists are the same (the histograms of every path) share one legend
    under the whole figure. Otherwise, where two or more panels have an entry named in `shared`
    (the runs' colours, say), those entries go into one legend under the figure, each named once,
    and each panel that has other labelled artists gets its own for them, under its x label and
    tick labels, in two columns past two entries, or in one where two would be wider than the
    panel (and so run into its neighbour's). Matplotlib's constrained layout then makes room for
    them, so a panel in a grid's next row starts below the legends above it, and the figure grows
    by the legends' height, so that the panels keep theirs."""
    import matplotlib.pyplot as plt
    from matplotlib.transforms import ScaledTranslation

    fig.set_layout_engine("constrained")
    fig.draw_without_rendering()  # lays the panels out (where their x labels end), drawing no pixels
    labelled = [(ax, *ax.get_legend_handles_labels()) for ax in axes]
    labelled = [(ax, handles, labels) for ax, handles, labels in labelled if handles]
    style = dict(fontsize=LEGEND_FONTSIZE, loc="upper center", frameon=False)
    below = {}  # each grid row's tallest legend, inches: the height the figure grows by for that row

    def under_figure(handles, labels) -> None:
        for ncol in range(min(len(labels), 4), 0, -1):  # as many columns as the figure's width holds
            legend = fig.legend(handles, labels, ncol=ncol, **{**style, "loc": "outside lower center"})
            if ncol == 1 or legend.get_window_extent().width <= fig.bbox.width:
                break
            legend.remove()
        below[None] = legend.get_window_extent().height / fig.dpi

    if len(labelled) > 1 and all(labels == labelled[0][2] for _, _, labels in labelled):
        under_figure(labelled[0][1], labelled[0][2])
        labelled = []
    # where panels repeat an entry of `shared`, all of them go under the figure, in their order (the
    # runs' colours: an MSAC run drawn in one panel only is named beside the C-MSAC runs)
    repeated = any(sum(label in labels for _, _, labels in labelled) > 1 for label in shared)
    common = [label for label in dict.fromkeys(shared) if repeated and any(label in l for _, _, l in labelled)]
    if common:
        handle = {label: h for _, handles, labels in reversed(labelled) for h, label in zip(handles, labels)}
        under_figure([handle[label] for label in common], common)
        labelled = [(ax, [h for h, l in zip(handles, labels) if l not in common],
                     [l for l in labels if l not in common]) for ax, handles, labels in labelled]
    for ax, handles, labels in labelled:
        if not handles:
            continue
        # anchored a fixed distance (inches) under its tick and x labels, so it stays there
        # as the layout resizes the panel
        gap = (ax.get_window_extent().y0 - ax.get_tightbbox().y0) / fig.dpi + 0.03
        anchor = ax.transAxes + ScaledTranslation(0, -gap, fig.dpi_scale_trans)
        for ncol in ((2, 1) if len(handles) > 2 else (1,)):
            legend = ax.legend(handles, labels, bbox_to_anchor=(0.5, 0), bbox_transform=anchor, ncol=ncol, **style)
            if legend.get_window_extent().width <= ax.get_window_extent().width:
                break
        spec = ax.get_subplotspec()
        row = spec.rowspan.start if spec is not None else 0
        below[row] = max(below.get(row, 0.0), legend.get_window_extent().height / fig.dpi + 0.03)
    # the layout takes the legends' room out of the panels; the figure grows by as much, so that
    # the panels keep their size however many entries the legends have (many runs' curves)
    width, height = fig.get_size_inches()
    fig.set_size_inches(width, height + sum(below.values()))
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    if vector:
        fig.set_layout_engine("none")  # the PNG's layout as it stands: laying it out again costs as much as drawing
        fig.canvas.print_figure(os.path.splitext(path)[0] + ".pdf", bbox_inches="tight")
    plt.close(fig)
