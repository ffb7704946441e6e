"""Every ```python block of docs/python.md runs, so that the examples cannot rot."""
import os
import re

import pytest

DOC = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "python.md")
BLOCKS = re.findall(r"```python\n(.*?)```", open(DOC).read(), re.S)


def test_the_page_has_examples():
    assert len(BLOCKS) >= 2


@pytest.mark.parametrize("code", BLOCKS, ids=[f"example{i}" for i in range(len(BLOCKS))])
def test_example_runs(code, capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("DOCKBENCH_FIGURE_DIR", str(tmp_path))
    exec(compile(code, DOC, "exec"), {})
    assert capsys.readouterr().out
    # A figure an example draws is written where it is told, and nowhere else.
    for figure in re.findall(r'"([a-z_]+\.png)"', code):
        assert (tmp_path / figure).stat().st_size > 10000
