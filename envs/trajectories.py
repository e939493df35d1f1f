"""Target paths on the tray, in the tray's own frame.

Every path is a pure jnp function ``f(t, params) -> (2,)`` giving the target's
(x, y) in metres in the tray frame for the phase t = step / T in [0, 1]. The
env lifts that point onto the tray surface. Parameters are arrays so that a
batch of episodes can carry different ones (the ellipse's semi-axes are drawn
per episode; the other paths are fixed and only sampled for uniformity).

All paths stay inside SAFE_HALF_WIDTH = 0.34 m of the tray centre, i.e. at
least two ball radii (2 x 0.03 m) inside the 0.4 m half-width edge.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

SAFE_HALF_WIDTH = 0.34  # 0.4 m tray half-width - 2 ball radii of 0.03 m

# S-curve control points: P0 and P3 fixed at the ends of the y axis, P1 and P2
# on opposite sides of that axis, which gives the S. The Bezier curve lies in
# the convex hull of its control points, so it is inside |x| <= 0.3, |y| <= 0.3.
S_CURVE_POINTS = np.array([[0.0, -0.3], [0.3, -0.1], [-0.3, 0.1], [0.0, 0.3]], np.float32)  # (4, 2)
SQUARE_POINTS = np.array(
    [[-0.25, -0.25], [0.25, -0.25], [0.25, 0.25], [-0.25, 0.25]], np.float32
)  # (4, 2), counter-clockwise
TRIANGLE_POINTS = np.array([[0.0, 0.28], [-0.25, -0.2], [0.25, -0.2]], np.float32)  # (3, 2)


def ellipse(t: jax.Array, params: jax.Array) -> jax.Array:
    """Ellipse centred on the tray, one lap for t in [0, 1].

    params: (2,) semi-axes (a, b) along the tray's x and y, drawn per episode.
    """
    angle = 2.0 * jnp.pi * t
    return jnp.stack([params[0] * jnp.cos(angle), params[1] * jnp.sin(angle)])


def s_curve(t: jax.Array, params: jax.Array = S_CURVE_POINTS) -> jax.Array:
    """Cubic Bezier (1-t)^3 P0 + 3(1-t)^2 t P1 + 3(1-t) t^2 P2 + t^3 P3.

    params: (4, 2) control points P0..P3.
    """
    p = jnp.asarray(params)
    s = 1.0 - t
    return s**3 * p[0] + 3.0 * s**2 * t * p[1] + 3.0 * s * t**2 * p[2] + t**3 * p[3]


def polyline(t: jax.Array, points: jax.Array) -> jax.Array:
    """Closed polyline through ``points`` (n, 2), at constant speed.

    t in [0, 1] is the fraction of the total perimeter travelled; t = 0 and t = 1
    are both the first point.
    """
    p = jnp.asarray(points)
    q = jnp.roll(p, -1, axis=0)  # each segment's end point
    lengths = jnp.linalg.norm(q - p, axis=-1)  # (n,)
    ends = jnp.cumsum(lengths)
    starts = ends - lengths
    s = jnp.clip(t, 0.0, 1.0) * ends[-1]  # arc length travelled
    # Index of the segment containing s; s == perimeter stays in the last one.
    i = jnp.clip(jnp.sum(s >= ends), 0, p.shape[0] - 1)
    frac = (s - starts[i]) / lengths[i]
    return p[i] + frac * (q[i] - p[i])


def square(t: jax.Array, params: jax.Array = SQUARE_POINTS) -> jax.Array:
    """Closed square through 4 fixed points, constant speed, one lap."""
    return polyline(t, params)


def triangle(t: jax.Array, params: jax.Array = TRIANGLE_POINTS) -> jax.Array:
    """Closed triangle through 3 fixed points, constant speed, one lap."""
    return polyline(t, params)


PATHS = {
    "ellipse": ellipse,
    "s_curve": s_curve,
    "square": square,
    "triangle": triangle,
}


FIXED_POINTS = {"s_curve": S_CURVE_POINTS, "square": SQUARE_POINTS, "triangle": TRIANGLE_POINTS}
# Rows of (x, y) that hold any path's parameters: the ellipse's semi-axes take one row, the
# fixed paths one per point.
MAX_ROWS = max(len(p) for p in FIXED_POINTS.values())


def sample_params(name: str, rng: jax.Array, axis_min: float = 0.1, axis_max: float = 0.3) -> jax.Array:
    """Per-episode path parameters: random semi-axes for the ellipse, the fixed
    points for the others."""
    if name == "ellipse":
        return jax.random.uniform(rng, (2,), minval=axis_min, maxval=axis_max)
    return jnp.asarray(FIXED_POINTS[name])


# --------------------------------------------------------------------------- several families at once
# An env over several path families (evaluation on every path in one program) keeps each
# episode's family as an index and its parameters as (MAX_ROWS, 2) rows, zero-padded.


def padded_params(name: str, rng: jax.Array, axis_min: float = 0.1, axis_max: float = 0.3) -> jax.Array:
    """sample_params as (MAX_ROWS, 2) rows: the same values (and the same draw), zero-padded."""
    rows = jnp.reshape(sample_params(name, rng, axis_min, axis_max), (-1, 2))
    return jnp.pad(rows, ((0, MAX_ROWS - rows.shape[0]), (0, 0)))


def _unpadded(name: str, rows: jax.Array) -> jax.Array:
    return rows[0] if name == "ellipse" else rows[: len(FIXED_POINTS[name])]


def point_of_family(names: tuple[str, ...], family: jax.Array, t: jax.Array, rows: jax.Array) -> jax.Array:
    """The (x, y) of path family ``names[family]`` (a traced index) at phase t, from padded rows.
    Each family's value is exactly what its own path function gives."""
    branches = [lambda t, rows, name=name: PATHS[name](t, _unpadded(name, rows)) for name in names]
    return jax.lax.switch(family, branches, t, rows)
