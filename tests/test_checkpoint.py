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
