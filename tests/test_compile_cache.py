"""The persistent compilation cache that train.py and evaluate.py turn on (cmsac_jax/compile_cache.py)."""

import os
import subprocess
import sys

import jax

from conftest import ROOT
from cmsac_jax import compile_cache


def _without_jax_setting(monkeypatch):
    monkeypatch.delenv("JAX_COMPILATION_CACHE_DIR", raising=False)


def test_programs_land_in_the_chosen_folder_and_a_later_process_loads_them(tmp_path):
    """A fresh process with CMSAC_COMPILE_CACHE set stores what it compiles there; the next one
    loads it, and counting() says so."""
    folder = tmp_path / "cache"
    env = {k: v for k, v in os.environ.items() if k != "JAX_COMPILATION_CACHE_DIR"}
    env.update({compile_cache.ENV_VAR: str(folder), "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS": "0"})
    code = ("from cmsac_jax import compile_cache; import jax, jax.numpy as jnp; d = compile_cache.enable()\n"
            "with compile_cache.counting() as c: jax.jit(lambda x: jnp.sin(x) * 2)(jnp.ones(3)).block_until_ready()\n"
            "print(d); print(c.message('it', 1.0, 1))")
    lines = []
    for _ in range(2):
        proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                              timeout=120)
        assert proc.returncode == 0, proc.stderr
        lines.append(proc.stdout.strip().splitlines()[-2:])
    assert lines[0] == [str(folder), "compiled it in 1.0 s"]
    assert lines[1] == [str(folder), "loaded it from the compilation cache in 1.0 s"]
    assert any(name.startswith("jit_") for name in os.listdir(folder))


def test_cache_count_message_names_what_the_cache_answered():
    c = compile_cache.CacheCount()
    assert c.message("the programs", 2.04, 3) == "compiled the programs in 2.0 s"
    c.hits = 2
    assert c.message("the programs", 2.04, 3) == "compiled the programs in 2.0 s (2 of 3 from the compilation cache)"
    c.hits = 3
    assert c.message("the programs", 2.04, 3) == "loaded the programs from the compilation cache in 2.0 s"


def test_default_folder_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert compile_cache.default_dir() == os.path.join(str(tmp_path), "cmsac-jax", "jax")


def test_off_compiles_without_a_cache(monkeypatch):
    _without_jax_setting(monkeypatch)
    before = jax.config.jax_compilation_cache_dir
    monkeypatch.setenv(compile_cache.ENV_VAR, "off")
    assert compile_cache.enable() is None
    assert jax.config.jax_compilation_cache_dir == before


def test_jax_own_setting_wins(monkeypatch, tmp_path):
    """With JAX_COMPILATION_CACHE_DIR set, JAX read it at import; enable() leaves it be."""
    before = jax.config.jax_compilation_cache_dir
    monkeypatch.setenv("JAX_COMPILATION_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv(compile_cache.ENV_VAR, str(tmp_path / "ours"))
    assert compile_cache.enable() == str(tmp_path)
    assert jax.config.jax_compilation_cache_dir == before
    assert not (tmp_path / "ours").exists()


def test_empty_setting_means_the_default(monkeypatch, tmp_path):
    _without_jax_setting(monkeypatch)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv(compile_cache.ENV_VAR, "  ")
    before = jax.config.jax_compilation_cache_dir
    try:
        assert compile_cache.enable() == os.path.join(str(tmp_path), "cmsac-jax", "jax")
        assert os.path.isdir(os.path.join(str(tmp_path), "cmsac-jax", "jax"))
    finally:
        jax.config.update("jax_compilation_cache_dir", before)


def test_unwritable_folder_warns_and_goes_on(monkeypatch, tmp_path, capsys):
    _without_jax_setting(monkeypatch)
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(compile_cache.ENV_VAR, str(blocker / "cache"))
    before = jax.config.jax_compilation_cache_dir
    assert compile_cache.enable() is None
    err = capsys.readouterr().err
    assert "compilation cache disabled" in err and compile_cache.ENV_VAR in err
    assert jax.config.jax_compilation_cache_dir == before
