"""``otmesh tables``: every number of sections 3.2 and 4.3 against otmesh's exact values."""

import json
import subprocess
import sys

from otmesh.exact.tables import _verdict, paper_tables, qsmax_estimate


def test_verdict_rule():
    # printed digits are the exact value rounded or truncated; anything else differs
    assert _verdict("8.529", 8.529411) == (True, "agrees (rounded)")
    assert _verdict("15.31", 15.3163)[1].startswith("agrees (truncated")
    assert not _verdict("1.9", 2.108)[0]
    assert _verdict("61/60", 61 / 60)[0] and not _verdict("5/3", 1.6)[0]


def test_rows_cover_the_paper_and_agree_where_the_paper_is_exact():
    rows = {(r["section"], r["quantity"]): r for r in paper_tables()}
    find = lambda sec, text: [r for (s, q), r in rows.items() if s == sec and text in q]
    # section 3.2: theta = 3, Q_s 8.529 / 1.667; theta2 = 1.8, the four regions 15.31 9.19 1.57 1.13
    for sec, text in [
        ("3.2.1", "theta"),
        ("3.2.1", "Q_s within the shock"),
        ("3.2.1", "Q_s outside"),
        ("3.2.2", "theta2"),
        ("3.2.2", "region 1"),
        ("3.2.2", "region 2"),
        ("3.2.2", "region 3"),
        ("3.2.2", "region 4"),
    ]:
        hits = find(sec, text)
        assert hits and all(r["agrees"] for r in hits), (sec, text, hits)
    # section 4.3: theta and Q_s at the boundary for both a and both (alpha1, alpha2)
    for text in ["theta [", "Q_s at the boundary"]:
        hits = find("4.3", text)
        assert len(hits) == 4 and all(r["agrees"] for r in hits), hits
    # the maxima: the paper's 1.9 and 6.8 (a = 0) come from the estimate qsmax, so they differ from
    # the exact maxima 2.108 and 6.508, and the table says so and shows qsmax's value
    mx = [r for r in find("4.3", "max Q_s [a=0,") if r["quantity"].startswith("max Q_s")]
    assert len(mx) == 2 and not any(r["agrees"] for r in mx)
    for r in mx:
        assert "estimate qsmax" in r["verdict"]
        assert abs(r["approximation"]["value"] - float(r["paper"])) < 0.05  # qsmax reproduces the print
    assert abs(qsmax_estimate(50.0) - 6.84) < 5e-3 and abs(qsmax_estimate(10.0) - 1.895) < 5e-3
    # a = 0.25, (50, 100): max Q_s 5.1 just outside the ring agrees
    assert all(r["agrees"] for r in find("4.3", "max Q_s [a=0.25, (alpha1, alpha2)=(50"))


def test_cli_tables_text_and_json():
    r = subprocess.run([sys.executable, "-m", "otmesh", "tables"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "8.529" in r.stdout and "15.31" in r.stdout and "qsmax" in r.stdout
    r = subprocess.run([sys.executable, "-m", "otmesh", "tables", "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    assert len(rows) >= 30 and {"section", "quantity", "paper", "exact", "approximation", "agrees", "verdict"} <= set(
        rows[0]
    )
