"""Top-down pictures of a tidying scene (like the paper's Fig. 7). matplotlib is imported here only."""

from __future__ import annotations

from pathlib import Path

from .model import HELD, Scene, TidyState

COLOURS = {"pink": "#ff69b4", "yellow": "#f2c200", "blue": "#3a6fd8", "green": "#2ca02c", "red": "#d62728",
           "orange": "#ff7f0e", "purple": "#9467bd", "white": "#dddddd", "black": "#222222"}


def render_scene(scene: Scene, state: TidyState, path: Path, title: str = "") -> Path:
    """Write a PNG of the grid, obstacles, landmarks, objects (block = square, basket = circle), robot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    grid = scene.grid
    fig, ax = plt.subplots(figsize=(grid.width * 0.7, grid.height * 0.7 + 0.5))
    for c in range(grid.size):
        x, y = grid.xy(c)
        ax.add_patch(Rectangle((x, y), 1, 1, facecolor="black" if c in grid.obstacles else "#f4efe6",
                               edgecolor="#999999", linewidth=0.6))
    for name, c in grid.landmarks:
        x, y = grid.xy(c)
        ax.text(x + 0.5, y + 0.08, name.replace("_", " "), ha="center", va="bottom", fontsize=5, color="#666666")
    for i, o in enumerate(scene.objects):
        cell = state.cells[i]
        if cell == HELD:
            continue
        x, y = grid.xy(cell)
        colour = COLOURS.get(o.cls, "#888888")
        if o.shape == "basket":
            ax.add_patch(Circle((x + 0.5, y + 0.5), 0.33, facecolor=colour, edgecolor="black", linewidth=0.8))
        else:
            ax.add_patch(Rectangle((x + 0.2, y + 0.2), 0.6, 0.6, facecolor=colour, edgecolor="black", linewidth=0.8))
    rx, ry = grid.xy(state.robot)
    ax.add_patch(Circle((rx + 0.5, ry + 0.5), 0.12, facecolor="none", edgecolor="red", linewidth=1.5))
    ax.set_xlim(0, grid.width)
    ax.set_ylim(0, grid.height)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=8)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
