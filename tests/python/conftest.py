"""Fixtures of the tearcloth Python tests.

Environment
- TC_TEST_BACKEND: "cpu" (default) or "cuda"; the backend every `ctx` uses.
  Asking for "cuda" where it is not available fails the tests (it does not
  skip them), so a GPU run cannot silently test the CPU.
- TC_TEST_THREADS: CPU worker threads of the contexts; default 2 (0 = all
  hardware threads). Results do not depend on it (see test_simulation.py).
- TC_SCENES_DIR: folder of the scene OBJ files; default <repo>/../shared/scenes.

The module under test is the one on PYTHONPATH: ctest points it at the build
tree (tests/python/CMakeLists.txt); after `pip install .` it is the installed one.
"""
import os
import pathlib

import pytest

import tearcloth

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]


def _backend():
    b = os.environ.get("TC_TEST_BACKEND", "cpu").strip().lower() or "cpu"
    if b not in ("cpu", "cuda"):
        raise pytest.UsageError(f"TC_TEST_BACKEND must be 'cpu' or 'cuda', not {b!r}")
    return b


def _threads():
    return int(os.environ.get("TC_TEST_THREADS", "2"))


def pytest_report_header(config):
    return (f"tearcloth {tearcloth.version()} from {tearcloth.__file__}; "
            f"backend {_backend()}, threads {_threads()}")


@pytest.fixture(scope="session")
def backend():
    return _backend()


@pytest.fixture
def make_ctx(backend):
    """Factory of contexts on the test backend; all are closed at teardown."""
    made = []

    def make(**kw):
        kw.setdefault("backend", backend)
        kw.setdefault("threads", _threads())
        c = tearcloth.Context(**kw)
        made.append(c)
        return c

    yield make
    for c in made:
        c.close()


@pytest.fixture
def ctx(make_ctx, backend):
    c = make_ctx()
    assert c.backend == backend
    return c


@pytest.fixture(scope="session")
def scenes_dir():
    d = os.environ.get("TC_SCENES_DIR")
    return pathlib.Path(d) if d else (REPO_ROOT / ".." / "shared" / "scenes").resolve()
