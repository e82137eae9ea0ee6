"""``raypile heap`` (issue 21, item 5): the base stress of a 3D heap from the command line.

Run in-process through ``main([...])`` on small grids (``--cells 48`` or ``64``). The CSV's
cells, times the cell area, carry the base force the summary prints, and with the supports
the weight, to 1e-9; every bad input exits with status 2, one line on stderr, nothing on
stdout and no file written.
"""

import re

import numpy as np
import pytest

from raypile.cli import ProgressBar, main, read_points

#: a stockpile whose march (and its check on cells twice as wide) holds at 48 cells
RIDGE = ["heap", "--phi", "30", "--path", "-1,0;1,0", "--cells", "48"]
#: a cone from the point (0.5, -0.25), at phi = 33 degrees on 64 cells
CONE = ["heap", "--path", "0.5,-0.25", "--cells", "64"]


def _summary(text):
    """``{name: numbers}`` of the summary's lines ``name: ... numbers ...``."""
    out = {}
    for line in text.splitlines():
        name, _, rest = line.partition(":")
        out[name] = [float(v) for v in re.findall(r"-?\d+\.?\d*(?:e[-+]?\d+)?", rest)]
    return out


def _read_csv(path):
    lines = path.read_text().splitlines()
    header = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    assert body[0] == "x,y,szz,sxz,syz,error"
    data = np.loadtxt(body[1:], delimiter=",", ndmin=2)
    return header, data


def test_a_stockpile_writes_a_csv_that_carries_the_weight_and_a_map(tmp_path, capsys):
    out, fig = tmp_path / "base.csv", tmp_path / "map.png"
    # "-1,0;1,0" after --path: a value starting with a minus sign is taken as the value
    assert main(RIDGE + ["--out", str(out), "--figure", str(fig)]) == 0
    printed, err = capsys.readouterr()
    assert err == ""  # no progress bar unless stderr is a terminal or --progress is given
    s = _summary(printed)
    weight, (fx, fy, fz) = s["weight"][0], s["base force"]
    assert fz == pytest.approx(weight, rel=1e-9)
    assert abs(fx) < 1e-9 * weight and abs(fy) < 1e-9 * weight
    assert re.search(r"^march: \d+ x \d+ cells of [\d.]+ .*; \d+ depth steps$", printed, re.M)
    assert "max base szz" in s and "heap" in s and "closure" in s
    header, data = _read_csv(out)
    assert any("compression positive" in h for h in header)
    x, y, szz = data[:, 0], data[:, 1], data[:, 2]
    dx = np.min(np.diff(np.unique(x)))
    assert np.min(np.diff(np.unique(y))) == pytest.approx(dx, rel=1e-9)
    assert np.sum(szz) * dx**2 == pytest.approx(weight, rel=1e-9)
    assert np.sum(data[:, 3]) * dx**2 == pytest.approx(fx, abs=1e-9 * weight)
    # the largest pressure printed is the largest cell in the table, where it says
    peak, px, py = s["max base szz"][:3]
    k = np.argmax(szz)
    assert szz[k] == pytest.approx(peak, rel=1e-5)
    assert (x[k], y[k]) == pytest.approx((px, py), abs=1e-5)
    assert np.all(data[:, 5] >= 0)
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and fig.stat().st_size > 10_000


def test_a_cone_with_a_second_pour_and_a_tunnel(tmp_path, capsys):
    out = tmp_path / "base.csv"
    # (at phi = 30: at 33 the march refuses the seam between the two pours' fabrics)
    args = CONE + ["--phi", "30", "--pour", "1.5,-0.25;2,0@0.6"]
    args += ["--support", "-3,-0.3,0,3,0.1,0.2"]
    assert main(args + ["--out", str(out)]) == 0
    printed = capsys.readouterr().out
    s = _summary(printed)
    assert "2 pours" in printed and "1 supports" in printed
    weight, base = s["weight"][0], s["base force"]
    tunnel = s["support 1 (-3,-0.3,0,3,0.1,0.2)"][-3:]
    assert 0 < tunnel[2] < weight
    # base and tunnel carry the weight, and no net horizontal force
    assert base[2] + tunnel[2] == pytest.approx(weight, rel=1e-9)
    assert base[0] + tunnel[0] == pytest.approx(0.0, abs=1e-9 * weight)
    assert base[1] + tunnel[1] == pytest.approx(0.0, abs=1e-9 * weight)
    header, data = _read_csv(out)
    dx = np.min(np.diff(np.unique(data[:, 0])))
    assert np.sum(data[:, 2]) * dx**2 == pytest.approx(base[2], rel=1e-9)
    assert any(h.startswith("# support 1 ") for h in header)
    # the base under the tunnel (it stands on the base) carries nothing
    under = (data[:, 1] > -0.3 + dx) & (data[:, 1] < 0.1 - dx) & (np.abs(data[:, 0]) < 1)
    assert not under.any()


def test_without_out_only_the_summary_is_printed(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(CONE + ["--closure", "osl", "--eta", "0.8"]) == 0
    printed = capsys.readouterr().out
    assert printed.splitlines()[0].startswith("heap: Heap(Medium3D(eta=0.8,")
    assert "x,y,szz" not in printed and list(tmp_path.iterdir()) == []


def test_the_progress_bar_goes_to_stderr_when_asked(capsys):
    assert main(CONE + ["--progress"]) == 0
    out, err = capsys.readouterr()
    last = err.split("\r")[-1]
    steps = int(_summary(out)["march"][-1])
    assert last == f"march [{'#' * 30}] {steps}/{steps} depth steps\n"
    assert "\r" not in out and "march [" not in out


def test_the_progress_bar_draws_at_most_once_per_percent():
    class Tty:
        text = ""

        def write(self, s):
            self.text += s

        def flush(self):
            pass

    t = Tty()
    bar = ProgressBar(t, width=10)
    for k in range(1, 1001):
        bar(k, 1000)
    assert t.text.count("\r") == 101 and t.text.endswith("1000/1000 depth steps\n")
    bar.close()  # already ended: nothing more
    assert t.text.endswith("steps\n")
    t2 = Tty()
    bar = ProgressBar(t2)
    bar(3, 10)
    bar.close()  # after an error: the line is ended, so the message starts on its own
    assert t2.text.endswith("3/10 depth steps\n")


def test_read_points():
    assert read_points(" -1,0 ; 1, 2.5", "--path") == [(-1.0, 0.0), (1.0, 2.5)]
    assert read_points("1e-3,-2", "--path") == [(0.001, -2.0)]


REFUSALS = [
    ("path-text", ["--path", "0,0;abc"], "--path: point 2 is 'abc', not x,y"),
    ("path-one-number", ["--path", "0,0;1"], "--path: point 2 is '1'"),
    ("path-empty", ["--path", ""], "--path is empty"),
    ("path-trailing", ["--path", "0,0;"], "--path: point 2 is ''"),
    ("path-nan", ["--path", "nan,0"], "--path: point 1 (nan,0) is not finite"),
    ("path-inf", ["--path", "0,0;inf,1"], "--path: point 2 (inf,1) is not finite"),
    ("path-missing", ["--height", "1"], "required: --path"),
    ("height-neg", ["--path", "0,0", "--height", "-1"], "--height -1 must be a positive"),
    ("height-nan", ["--path", "0,0", "--height", "nan"], "--height nan must be a positive"),
    ("height-text", ["--path", "0,0", "--height", "one"], "invalid float value"),
    ("pour-no-at", ["--path", "0,0", "--pour", "1,0"], "--pour 1: '1,0' is not POINTS@HEIGHT"),
    ("pour-neg", ["--path", "0,0", "--pour", "1,0@-2"], "--pour 1: the height -2 must be"),
    ("pour-text", ["--path", "0,0", "--pour", "1,0@x"], "the height 'x' after '@'"),
    (
        "pour-nan-2",
        ["--path", "0,0", "--pour", "1,0@0.5", "--pour", "1,0;nan,1@0.5"],
        "--pour 2: point 2 (nan,1) is not finite",
    ),
    ("support-3", ["--path", "0,0", "--support", "1,2,3"], "--support 1: '1,2,3' is not six"),
    (
        "support-outside",
        ["--path", "0,0", "--support", "10,10,0,11,11,1"],
        "--support 1: the support (10.0, 10.0, 0.0, 11.0, 11.0, 1.0) lies outside the heap",
    ),
    ("support-empty", ["--path", "0,0", "--support", "1,0,0,0,1,1"], "is empty"),
    ("support-below", ["--path", "0,0", "--support", "-1,-1,-0.5,1,1,0.2"], "below the base"),
    (
        "support-overlap",
        ["--path", "0,0", "--support", "-1,-1,0,0,0,0.2", "--support", "-0.5,-0.5,0,1,1,0.2"],
        "--support 2: the box (-0.5, -0.5, 0.0, 1.0, 1.0, 0.2) overlaps that of --support 1",
    ),
    (
        "non-hyperbolic",
        ["--path", "0,0", "--secondary", "D3", "--mu-tilde", "5"],
        "is not hyperbolic",
    ),
    ("d3-no-mu", ["--path", "0,0", "--secondary", "d3"], "--secondary D3 needs --mu-tilde"),
    ("mu-without-d3", ["--path", "0,0", "--mu-tilde", "1"], "--mu-tilde goes with --secondary D3"),
    ("secondary-d2", ["--path", "0,0", "--secondary", "D2"], "invalid choice: 'D2'"),
    ("closure-unknown", ["--path", "0,0", "--closure", "XYZ"], "invalid choice: 'XYZ'"),
    ("closure-ife", ["--path", "0,0", "--closure", "IFE"], "invalid choice: 'IFE'"),
    ("osl-no-eta", ["--path", "0,0", "--closure", "osl"], "--closure OSL needs --eta"),
    ("osl-eta-bounds", ["--path", "0,0", "--closure", "OSL", "--eta", "5"], "Coulomb bounds"),
    ("eta-fpa", ["--path", "0,0", "--eta", "0.8"], "--eta goes with --closure OSL"),
    ("phi-95", ["--path", "0,0", "--phi", "95"], "= 95.0 degrees is outside"),
    ("phi-nan", ["--path", "0,0", "--phi", "nan"], "must be finite"),
    ("rho-neg", ["--path", "0,0", "--rho-g", "-1"], "--rho-g -1 must be a positive"),
    ("cells-8", ["--path", "0,0", "--cells", "8"], "--cells = 8 must be between 16 and 4096"),
    ("cells-huge", ["--path", "0,0", "--cells", "4096"], "fewer cells"),
    ("cells-float", ["--path", "0,0", "--cells", "1.5"], "invalid int value"),
    (
        "unwritable-out",
        ["--path", "0,0", "--phi", "30", "--cells", "48", "--out", "/nonexistent/d/base.csv"],
        "No such file",
    ),
]


@pytest.mark.parametrize("argv, text", [pytest.param(a, t, id=i) for i, a, t in REFUSALS])
def test_bad_input_exits_with_status_2_and_one_line(tmp_path, capsys, monkeypatch, argv, text):
    monkeypatch.chdir(tmp_path)
    figure = tmp_path / "map.png"
    try:
        code = main(["heap", *argv, "--figure", str(figure)])
    except SystemExit as exc:  # argparse usage errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert text in lines[0], lines[0]
    assert lines[0].startswith(("raypile: error: ", "raypile heap: error: "))
    assert list(tmp_path.iterdir()) == []


def test_a_warning_is_one_named_line_on_stderr(tmp_path, capsys):
    # an oblique bent ridge (no grid turned along it): the march warns that its ends are
    # not converged
    out = tmp_path / "b.csv"
    assert main(["heap", "--path", "0,0;2,1;3,3", "--cells", "32", "--out", str(out)]) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(err) == 1
    assert err[0].startswith("raypile: warning (AccuracyWarning): a ridge line of this heap")
