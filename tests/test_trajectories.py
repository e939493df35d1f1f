"""Target paths: safe area, continuity, constant speed, shapes."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs import trajectories as tr

T = jnp.linspace(0.0, 1.0, 2001)
EXTREME_ELLIPSES = [jnp.array(ab) for ab in ([0.3, 0.3], [0.1, 0.3], [0.3, 0.1])]


def path_points(name, params=None):
    fn = tr.PATHS[name]
    if params is None:
        return np.asarray(jax.vmap(fn)(T))
    return np.asarray(jax.vmap(lambda t: fn(t, params))(T))


ALL = [("ellipse", p) for p in EXTREME_ELLIPSES] + [("s_curve", None), ("square", None), ("triangle", None)]


@pytest.mark.parametrize("name,params", ALL)
def test_path_stays_two_ball_radii_inside_the_edge(name, params):
    pts = path_points(name, params)
    assert np.max(np.abs(pts)) <= 0.4 - 2 * 0.03 + 1e-6


@pytest.mark.parametrize("name,params", ALL)
def test_path_is_continuous(name, params):
    pts = path_points(name, params)
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=-1)
    # 2000 intervals over a path of at most ~2 m: no jump beyond 2 mm.
    assert steps.max() < 2e-3


@pytest.mark.parametrize("name,points", [("square", tr.SQUARE_POINTS), ("triangle", tr.TRIANGLE_POINTS)])
def test_polylines_move_at_constant_speed(name, points):
    steps = np.linalg.norm(np.diff(path_points(name), axis=0), axis=-1)
    perimeter = np.sum(np.linalg.norm(np.roll(points, -1, 0) - points, axis=-1))
    speed = perimeter / (len(T) - 1)
    # Only the few intervals that cut across a corner are shorter.
    off = np.abs(steps - speed) > 1e-3 * speed
    assert np.count_nonzero(off) <= len(points)


@pytest.mark.parametrize("name,points", [("square", tr.SQUARE_POINTS), ("triangle", tr.TRIANGLE_POINTS)])
def test_polylines_pass_through_their_points_and_close(name, points):
    pts = path_points(name)
    for p in points:
        assert np.min(np.linalg.norm(pts - p, axis=-1)) < 1e-3
    np.testing.assert_allclose(pts[0], pts[-1], atol=1e-6)


def test_ellipse_is_one_closed_lap_with_its_semi_axes():
    pts = path_points("ellipse", jnp.array([0.25, 0.15]))
    np.testing.assert_allclose(pts[0], pts[-1], atol=1e-6)
    np.testing.assert_allclose(np.abs(pts).max(axis=0), [0.25, 0.15], atol=1e-5)


def test_ellipse_semi_axes_are_sampled_in_range():
    keys = jax.random.split(jax.random.PRNGKey(0), 200)
    ab = np.asarray(jax.vmap(lambda k: tr.sample_params("ellipse", k))(keys))
    assert ab.shape == (200, 2)
    assert np.all((ab >= 0.1) & (ab <= 0.3)) and ab.std() > 0.03


def test_s_curve_is_the_cubic_bezier_and_s_shaped():
    p = tr.S_CURVE_POINTS
    t = 0.3
    expected = (1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1] + 3 * (1 - t) * t**2 * p[2] + t**3 * p[3]
    np.testing.assert_allclose(tr.s_curve(jnp.float32(t)), expected, rtol=1e-5)
    pts = path_points("s_curve")
    np.testing.assert_allclose(pts[0], p[0], atol=1e-6)
    np.testing.assert_allclose(pts[-1], p[3], atol=1e-6)
    # P1 and P2 lie on opposite sides of the chord P0-P3, and the curve's
    # signed curvature changes sign once: an S, not a C.
    cross = lambda a, b: a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]  # z of the 2-D cross product
    chord = p[3] - p[0]
    side = lambda q: np.sign(cross(chord, q - p[0]))
    assert side(p[1]) == -side(p[2]) != 0
    s = np.linspace(0.0, 1.0, 1001)[:, None]
    p = p.astype(np.float64)
    d1 = 3 * (1 - s) ** 2 * (p[1] - p[0]) + 6 * (1 - s) * s * (p[2] - p[1]) + 3 * s**2 * (p[3] - p[2])
    d2 = 6 * (1 - s) * (p[2] - 2 * p[1] + p[0]) + 6 * s * (p[3] - 2 * p[2] + p[1])
    curv = cross(d1, d2)
    curv = np.sign(curv[np.abs(curv) > 1e-9])
    assert np.count_nonzero(np.diff(curv)) == 1


@pytest.mark.parametrize("name", tr.PATHS)
def test_padded_params_give_each_family_its_own_path_exactly(name):
    # an env over several families keeps every episode's parameters as padded rows
    names = tuple(tr.PATHS)
    key = jax.random.PRNGKey(3)
    rows = tr.padded_params(name, key)
    assert rows.shape == (tr.MAX_ROWS, 2)
    # compiled, with the parameters as arguments and the family batched: as the env runs them
    own = jax.jit(jax.vmap(tr.PATHS[name], in_axes=(0, None)))(T, tr.sample_params(name, key))
    family = jnp.full(T.shape, names.index(name), jnp.int32)
    via_family = jax.jit(jax.vmap(lambda f, t, r: tr.point_of_family(names, f, t, r), in_axes=(0, 0, None)))(
        family, T, rows)
    np.testing.assert_array_equal(np.asarray(via_family), np.asarray(own))
