"""The committed reports in reports/ must be what the current code generates."""
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_committed_reports_are_current(tmp_path):
    spec = importlib.util.spec_from_file_location("generate", ROOT / "reports" / "generate.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    stale = []
    for path in gen.generate(tmp_path):
        committed = ROOT / "reports" / path.name
        if not committed.exists() or committed.read_bytes() != path.read_bytes():
            stale.append(path.name)
    assert not stale, f"stale reports (run python reports/generate.py): {stale}"
