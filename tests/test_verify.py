"""`fowtbench verify --quick` end to end: every study passes against its stated tolerance,
metrics.json has the issue's schema, and the HTML report is self-contained (every figure
embedded as a PNG that decodes)."""
import base64
import json
import re
import subprocess
import sys
import zlib

import pytest

from fowtbench.studies.registry import STUDIES

#: the whole quick verification in a subprocess (about a minute on 2 cores)
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify")
    r = subprocess.run([sys.executable, "-m", "fowtbench.cli", "verify", "--quick", "--out", str(out), "--workers",
                        "2", "--quiet"], capture_output=True, text=True)
    return out, r


def test_quick_verification_passes(quick):
    out, r = quick
    assert r.returncode == 0, r.stdout + r.stderr
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["studies"]) == set(STUDIES)
    for name, s in doc["studies"].items():
        assert set(s) >= {"passed", "tolerance", "metrics"}, name
        assert s["passed"] is True, (name, s.get("error"), s["metrics"])
        assert s["tolerance"], name  # every study states what it is held to


def test_quick_metrics_meet_the_headline_tolerances(quick):
    """The claims of the issue, read back from metrics.json: the exact formulations are
    invariant under the yaw offset to round-off, the small-angle error grows with psi0,
    Kane exact agrees with Exudyn."""
    out, _ = quick
    st = json.loads((out / "metrics.json").read_text())["studies"]
    ys = st["yaw_offset_sweep"]["metrics"]
    assert ys["psi0_deg"] == list(range(0, 181, 15))
    assert ys["max_error_kane_exact"] < 1e-8 and ys["max_error_exudyn"] < 1e-8
    small = ys["error"]["kane-small"]
    assert small[0] == 0.0 and all(b > a for a, b in zip(small[1:], small[2:]))  # strictly growing
    assert small[1] > 1e5 * ys["max_error_kane_exact"]
    kx = st["kane_vs_exudyn"]["metrics"]["benchmarks/oc4semi_rigid.toml"]
    assert kx["max_nrms_kane_exact"] < 5e-3 < 0.1 < kx["max_nrms_kane_small"]


def test_report_is_self_contained_and_every_figure_decodes(quick):
    out, _ = quick
    html = (out / "report.html").read_text()
    assert "<table>" in html.split("<h2")[0]  # summary table up front
    for name in STUDIES:
        assert f'id="{name}"' in html
    assert not re.search(r'<img[^>]+src="(?!data:image/png;base64,)', html)  # nothing external
    imgs = re.findall(r'src="data:image/png;base64,([^"]+)"', html)
    assert len(imgs) >= len(STUDIES)
    for b64 in imgs:
        png = base64.b64decode(b64, validate=True)
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        # the IDAT stream inflates: a complete image, not a truncated file
        idat = b"".join(png[m.end():m.end() + int.from_bytes(png[m.start() - 4:m.start()], "big")]
                        for m in re.finditer(b"IDAT", png))
        assert len(zlib.decompress(idat)) > 1000


def test_report_shows_failed_and_not_run_studies(tmp_path):
    """A failed study shows FAIL and its traceback, a study without its inputs 'not run'
    with the reason; the summary counts them; a figure that is not a PNG is refused."""
    from fowtbench.report import embed_png, write_report
    from fowtbench.studies.base import StudyResult

    rs = [StudyResult("a", "Study A", False, {"x": 1.0}, {"x": 2.0}, result="x = 2 > 1", error="Traceback: boom"),
          StudyResult("b", "Study B", None, skipped="the shared data folder is missing")]
    for r in rs:
        r.runtime = 1.0
    html = write_report(rs, tmp_path / "r.html", {"quick": True}).read_text()
    assert "0 passed, 1 failed, 1 not run" in html
    assert 'class="fail"' in html and "Traceback: boom" in html
    assert "the shared data folder is missing" in html and 'class="skip"' in html
    (tmp_path / "x.png").write_text("not a png")
    with pytest.raises(ValueError, match="not a PNG"):
        embed_png(tmp_path / "x.png")
