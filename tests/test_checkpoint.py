"""Checkpointer.save no longer needs the device buffers once it returns (its files are written in
the background)."""

import jax
import jax.numpy as jnp
import numpy as np

from cmsac_jax.checkpoint import Checkpointer


def test_save_survives_the_device_buffers_being_freed(tmp_path):
    """The training loop donates its state to the next chunk right after `save` returns, so the
    save must no longer need the device buffers by then."""
    ckpt = Checkpointer(str(tmp_path / "checkpoints"))
    state = {"replay": jnp.arange(3_000_000, dtype=jnp.float32), "params": jnp.full((64, 64), 0.5)}
    on_host = jax.tree.map(np.asarray, state)
    ckpt.save(7, state, {"actor": state["params"][:2]}, {"chunk": 1})
    for x in jax.tree.leaves(state):
        x.delete()  # what donation does to them
    ckpt.wait()
    assert ckpt.steps() == [7]
    abstract = jax.tree.map(lambda x: jax.ShapeDtypeStruct(x.shape, x.dtype), on_host)
    restored, meta = ckpt.restore_state(7, abstract)
    assert meta["chunk"] == 1 and meta["step"] == 7
    for k in on_host:
        np.testing.assert_array_equal(restored[k], on_host[k])
    ckpt.close()


def _best_of(run, resumed_step):
    from cmsac_jax.runner import BestActor

    return BestActor(str(run), resumed_step)


def test_the_best_actor_is_saved_only_when_it_scores_higher(tmp_path):
    best = _best_of(tmp_path, 0)
    actor = lambda v: {"w": np.full(3, v, np.float32)}
    row = lambda v: {"eval/target_reward": v, "eval/return_phase1": 9.0}  # the target reward is the measure
    assert not best.improves(0, row(0.9)), "before training: not a candidate"
    assert not best.improves(400, row(None)), "NaN (None in the metrics): not a candidate"
    assert best.summary() is None
    for step, value in [(800, 0.2), (1200, 0.5), (1600, 0.5), (2000, 0.4)]:
        if best.improves(step, row(value)):
            best.save(step, row(value), actor(step), {"chunk": step // 400})
    best.ckpt.wait()
    assert best.summary() == {"env_steps": 1200, "metric": "eval/target_reward", "value": 0.5}, "a tie keeps the earlier"
    assert best.ckpt.steps() == [1200]
    restored, meta = best.ckpt.restore_actor(1200, {"w": jax.ShapeDtypeStruct((3,), np.float32)})
    np.testing.assert_array_equal(restored["w"], actor(1200)["w"])
    assert meta["value"] == 0.5 and meta["chunk"] == 3
    best.ckpt.close()


def test_a_resume_keeps_an_earlier_best_and_moves_a_later_one_aside(tmp_path, capsys):
    best = _best_of(tmp_path, 0)
    best.save(800, {"eval/target_reward": 0.3}, {"w": np.zeros(2)}, {})
    best.ckpt.close()
    kept = _best_of(tmp_path, 800)  # resumed from the checkpoint at 800: the best so far stands
    assert kept.summary() == {"env_steps": 800, "metric": "eval/target_reward", "value": 0.3}
    assert kept.improves(1200, {"eval/target_reward": 0.6}) and not kept.improves(1200, {"eval/target_reward": 0.3})
    kept.save(1200, {"eval/target_reward": 0.6}, {"w": np.ones(2)}, {})
    kept.ckpt.close()
    assert not (tmp_path / "best.replaced").exists()
    resumed = _best_of(tmp_path, 800)  # killed after 1200's best, resumed from 800 again
    assert resumed.summary() is None, "800's best was replaced by 1200's, which the resumed run trains again"
    assert resumed.ckpt.steps() == []
    assert [p.name.split("-")[0] for p in (tmp_path / "best.replaced").iterdir()] == ["1200"], "kept, not deleted"
    assert "step(s) [1200] aside" in capsys.readouterr().err
    resumed.ckpt.close()
