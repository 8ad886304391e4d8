"""The Python getting-started program (sample_host/hello.py, shown in
docs/getting-started-python.md) runs and does what the page says: the lower
half comes off as the one new piece and falls, and the OBJ it writes holds
the cloth's mesh."""
import importlib.util

import numpy as np

import tcutil
from conftest import REPO_ROOT, _backend


def test_hello_py_drags_a_knife_across_and_the_lower_half_comes_off(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("hello", REPO_ROOT / "sample_host" / "hello.py")
    hello = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hello)
    out = tmp_path / "hello.obj"
    assert hello.main(str(out), backend=_backend()) == 0
    printed = capsys.readouterr().out
    assert printed.count("came off") == 1
    pos, uv, faces = tcutil.read_obj(out)
    assert len(faces) > 2048 and np.all(np.isfinite(pos))
    assert pos[:, 1].min() < -0.5  # the lower half fell
