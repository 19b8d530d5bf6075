"""docs/performance.md is rendered by bench/peers.py from the measurements it keeps in
docs/performance/run.json: the committed document is that rendering, every table in it has
rows, and the guard against empty tables catches one."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def peers():
    spec = importlib.util.spec_from_file_location("peers", ROOT / "bench" / "peers.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # no side effects: the measuring is in main()
    return module


def run():
    return json.loads((ROOT / "docs" / "performance" / "run.json").read_text(encoding="utf-8"))


def test_the_document_is_its_measurements_rendered():
    doc = (ROOT / "docs" / "performance.md").read_text(encoding="utf-8")
    assert peers().render(run(), plots=False) == doc


def test_every_table_has_rows():
    p = peers()
    doc = (ROOT / "docs" / "performance.md").read_text(encoding="utf-8")
    assert doc.count("|---") >= 6
    assert p.tables_without_rows(doc) == []
    # The guard finds an empty table, at the end of a document or before text …
    assert p.tables_without_rows("| a | b |\n|---|---|\n\ntext\n") == ["| a | b |"]
    assert p.tables_without_rows("x\n| a |\n|---|") == ["| a |"]
    # … and refuses to render one: a run whose thread-scaling measurements are missing.
    broken = run()
    broken["scaling"] = []
    with pytest.raises(SystemExit, match="tables without rows"):
        p.render(broken, plots=False)


def test_the_speed_error_plot_labels_only_the_pareto_front():
    front = peers().pareto([(5.0, 3e-7, "a"), (4.0, 4e-7, "b"), (9.0, 1e-7, "c"), (6.0, 5e-7, "d")])
    assert [label for _, _, label in front] == ["b", "a", "c"]
