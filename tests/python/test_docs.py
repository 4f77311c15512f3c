"""The tutorial in docs/ runs: its ```python blocks execute in order, in one namespace."""
import pathlib
import re

import pytest

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"


@pytest.mark.parametrize("page", sorted(p.name for p in DOCS.glob("*.md")))
def test_code_blocks_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # whatever a page writes lands in a temporary folder
    text = (DOCS / page).read_text()
    namespace = {"__name__": "__docs__"}
    for i, block in enumerate(re.findall(r"```python\n(.*?)```", text, flags=re.S)):
        exec(compile(block, f"{page}, block {i + 1}", "exec"), namespace)
