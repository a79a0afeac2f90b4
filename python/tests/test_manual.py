"""The Python example of the manual (section 12) runs as written."""
import os

MANUAL = os.path.join(os.path.dirname(__file__), "..", "..", "doc", "manual.md")


def test_the_manual_example_runs(tmp_path, monkeypatch):
    text = open(MANUAL, encoding="utf-8").read()
    section = text[text.index("## 12. Python"):]
    code = section[section.index("```python\n") + len("```python\n"):section.index("```\n", section.index("```python"))]
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(code, "manual.md section 12", "exec"), scope)
    assert scope["s"].number_of_surfels == 1902  # what the example's comment says
    assert scope["vectors"].shape == (1902, 8)
    assert (tmp_path / "ball.ply").exists()
