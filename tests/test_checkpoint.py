"""Checkpointer.save no longer needs the device buffers once it returns (its files are written in
the background)."""

import os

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


def test_steps_between_background_saves_keep_the_kept_steps(tmp_path, caplog):
    """The training loop lists the kept checkpoints before each save, while the previous save
    may still be deleting the oldest in the background: the list must be the manager's own, not a
    read of the folder (which once put steps being deleted back on it: each then deleted twice,
    one step too many left on disk, and at times a crash on a half-deleted folder)."""
    import logging
    import os

    caplog.set_level(logging.WARNING)
    ckpt = Checkpointer(str(tmp_path / "checkpoints"), max_to_keep=2)
    state = {"a": jnp.ones((64, 1024)), "b": [jnp.zeros(100) for _ in range(20)]}
    for i in range(1, 13):
        assert ckpt.steps() == [400 * j for j in range(max(1, i - 2), i)]
        ckpt.save(400 * i, state, {"w": jnp.ones((4, 4))}, {"chunk": i})
    ckpt.wait()
    ckpt.close()
    on_disk = sorted(int(p) for p in os.listdir(tmp_path / "checkpoints") if p.isdigit())
    assert on_disk == [4400, 4800], "max_to_keep=2 leaves the last two"
    assert not [r for r in caplog.records if "for deletion" in r.getMessage()], "no step deleted twice"


def test_a_reader_lists_the_steps_of_a_run_deleting_its_old_ones(tmp_path):
    """evaluate.py may read a run that is training: a step deleted while orbax lists the folder
    (opening it, or reading it again) is read again, not raised."""
    import threading
    import time

    directory = str(tmp_path / "checkpoints")
    writer, done, errors = Checkpointer(directory, max_to_keep=1), threading.Event(), []

    def train():
        step = 0
        while not done.is_set():
            step += 1
            writer.save(step, None, {"w": jnp.ones((4, 4))}, {"chunk": step})
        writer.wait()

    thread = threading.Thread(target=train)
    thread.start()
    try:
        opened, t0 = 0, time.time()
        while time.time() - t0 < 4:
            try:
                reader = Checkpointer(directory, read_only=True)
                reader.steps()
                reader.close()
                opened += 1
            except Exception as e:  # what a reader raised on its own
                errors.append(repr(e))
    finally:
        done.set()
        thread.join()
        writer.close()
    assert opened > 20 and not errors, (opened, errors[:3])


def _best_of(run, resumed_step):
    from cmsac_jax.runner import BestActor, settle_best

    settle_best(str(run), resumed_step)
    return BestActor(str(run), resumed_step)


def test_the_best_actor_is_saved_only_when_it_scores_higher(tmp_path):
    best = _best_of(tmp_path, 0)
    actor = lambda v: {"w": np.full(3, v, np.float32)}
    row = lambda v: {"eval/target_reward": v, "eval/return_phase1": 9.0}  # the target reward is the measure
    assert not best.improves(0, row(0.9)), "before training: not a candidate"
    assert not best.improves(400, row(None)), "NaN (None in the metrics): not a candidate"
    assert not best.improves(400, row(float("nan")))
    assert best.best is None
    for step, value in [(800, 0.2), (1200, 0.5), (1600, 0.5), (2000, 0.4)]:
        if best.improves(step, row(value)):
            best.save(step, row(value), actor(step), {"chunk": step // 400})
    best.ckpt.wait()
    assert best.best == {"env_steps": 1200, "metric": "eval/target_reward", "value": 0.5,
                              "since_env_steps": 0}, "a tie keeps the earlier"
    assert best.ckpt.steps() == [800, 1200], "800 stays until no checkpoint a resume could use comes before 1200"
    best.prune(1199)
    assert best.ckpt.steps() == [800, 1200]
    best.prune(1200)
    assert best.ckpt.steps() == [1200]
    restored, meta = best.ckpt.restore_actor(1200, {"w": jax.ShapeDtypeStruct((3,), np.float32)})
    np.testing.assert_array_equal(restored["w"], actor(1200)["w"])
    assert meta["value"] == 0.5 and meta["chunk"] == 3
    best.ckpt.close()


def test_a_resume_finds_the_best_as_of_its_checkpoint(tmp_path, capsys):
    from cmsac_jax.runner import read_best, settle_best

    best = _best_of(tmp_path, 0)
    best.save(800, {"eval/target_reward": 0.3}, {"w": np.zeros(2)}, {})
    best.save(1200, {"eval/target_reward": 0.6}, {"w": np.ones(2)}, {})  # then killed, with a checkpoint at 800
    best.ckpt.close()
    resumed = _best_of(tmp_path, 800)
    assert resumed.best == {"env_steps": 800, "metric": "eval/target_reward", "value": 0.3,
                                 "since_env_steps": 0}, "the best as of the checkpoint is the one to beat"
    assert not resumed.improves(1200, {"eval/target_reward": 0.3}) and resumed.improves(1200, {"eval/target_reward": 0.4})
    resumed.ckpt.close()
    assert [p.name.split("-")[0] for p in (tmp_path / "best.replaced").iterdir()] == ["1200"], "kept, not deleted"
    assert "step(s) [1200] aside" in capsys.readouterr().err
    settle_best(str(tmp_path), 0)  # as a resume with train.keep_best=false from a run with no checkpoint yet
    assert read_best(str(tmp_path)) is None and len(list((tmp_path / "best.replaced").iterdir())) == 2
    late = _best_of(tmp_path, 4000)  # a run resumed at 4000 with no best: its best is that of the evaluations since
    late.save(4400, {"eval/target_reward": 0.1}, {"w": np.zeros(2)}, {})
    late.ckpt.close()
    assert read_best(str(tmp_path)) == {"env_steps": 4400, "metric": "eval/target_reward", "value": 0.1,
                                        "since_env_steps": 4000}


def test_only_the_late_wakes_of_an_aborted_read_are_dropped():
    """The unraisable-exception filter drops a closed event loop's `call_soon_threadsafe` error
    (tensorstore's reads still in flight when a damaged step's restore gave up) and passes every
    other unraisable error on to the hook before it."""
    import asyncio
    import types

    from cmsac_jax.checkpoint import _aborted_read_noise

    loop = asyncio.new_event_loop()
    loop.close()
    try:
        loop.call_soon_threadsafe(lambda: None)
    except RuntimeError as e:
        late_wake = e
    try:
        raise RuntimeError("Event loop is closed")  # the same words, from elsewhere
    except RuntimeError as e:
        elsewhere = e
    passed_on = []
    hook = _aborted_read_noise(passed_on.append)
    unraisable = [types.SimpleNamespace(exc_type=type(e), exc_value=e, exc_traceback=e.__traceback__, object=None)
                  for e in (late_wake, elsewhere, ValueError("a real problem"))]
    for u in unraisable:
        hook(u)
    assert passed_on == unraisable[1:]


def test_a_writer_closed_at_once_removes_a_killed_saves_leftovers(tmp_path):
    """A writing Checkpointer removes a killed save's temporary folders in the background as it
    opens; closed right after, as a resume with nothing to train does, and the process then ending,
    it must have finished that, not left the thread to fail at exit ("cannot schedule new futures
    after shutdown", with a traceback) and the folders behind."""
    import subprocess
    import sys

    directory = tmp_path / "checkpoints"
    for i in range(30):
        leftover = directory / f"{i}.orbax-checkpoint-tmp-{1000 + i}" / "state"
        leftover.mkdir(parents=True)
        for j in range(20):
            (leftover / f"part{j}").write_text("x" * 1000)
    code = f"from cmsac_jax.checkpoint import Checkpointer; Checkpointer({str(directory)!r}, max_to_keep=None).close()"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    assert os.listdir(directory) == []
