"""Every number sections 3.2 and 4.3 of the paper state, against the exact value otmesh computes.

:func:`paper_tables` returns rows (dicts) that ``otmesh tables`` prints. Each row has the paper's
value as printed, otmesh's exact value, the value of the paper's approximation where the paper
used one (e.g. `qsmax` for the maximum of Q_s) and a verdict: ``agrees (rounded)`` /
``agrees (truncated)`` when the printed digits are the exact value rounded or cut, else
``differs`` with the reason.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from .linear import linear_features
from .profiles import periodic_shock, rho_sech
from .radial import radial


def _verdict(paper: str, exact: float) -> tuple[bool, str]:
    """Do the printed digits match the exact value (rounded or truncated)?"""
    if "/" in paper:
        ok = abs(float(Fraction(paper)) - exact) <= 1e-9 * max(1.0, abs(exact))
        return ok, "agrees (exact fraction)" if ok else "differs"
    digits = len(paper.split(".")[1]) if "." in paper else 0
    unit = 10.0**-digits
    p = float(paper)
    if abs(exact - p) <= 0.5 * unit * (1 + 1e-12):
        return True, "agrees (rounded)"
    if p <= exact < p + unit:
        return True, "agrees (truncated, not rounded)"
    return False, "differs"


def _row(section, quantity, paper, exact, approx: tuple[str, float] | None = None, note="", why="", loose=None):
    ok, verdict = _verdict(paper, exact)
    if not ok and loose is not None and abs(exact - float(paper)) <= loose * abs(float(paper)):
        # the paper states this one as an approximation ("approximately 1/4", "a scale factor of sqrt 5")
        ok, verdict = (
            True,
            f"agrees with the paper's 'approximately' (within {100 * abs(exact / float(paper) - 1):.2g}%)",
        )
    if not ok and why:
        verdict = f"differs: {why}"
    return {
        "section": section,
        "quantity": quantity,
        "paper": str(paper),
        "exact": float(exact),
        "approximation": None if approx is None else {"formula": approx[0], "value": float(approx[1])},
        "agrees": ok,
        "verdict": verdict,
        "note": note,
    }


def qsmax_estimate(alpha1: float) -> float:
    """The paper's estimate `qsmax` of max Q_s for a = 0 (Q_s of `QSbu` at R = 2/sqrt(alpha2))."""
    t4 = math.tanh(4.0)
    u = (4 + alpha1 * t4) / (4 - alpha1 * (1 - t4))
    return 0.5 * (u + 1 / u)


def _qs(l1, l2):
    return 0.5 * (l1 / l2 + l2 / l1)


def linear_rows() -> list[dict]:
    rows = []
    # 3.2.1: rho1 = 1 + 50 sum sech^2(50 (sqrt2 x' - n)), e1 = (1, 1)/sqrt2
    lf = linear_features(periodic_shock(50.0), direction=(1, 1))
    L = lf.period
    r_in, r_out = float(lf.rho1(0.0)), float(lf.rho1(L / 2))  # on the shock, midway between shocks
    l_in, l_out = lf.theta1 / r_in, lf.theta1 / r_out
    s = "3.2.1"
    rows.append(_row(s, "theta", "3", lf.theta, note="3 + O(exp(-50)): the image sum makes it 3 to rounding"))
    rows.append(_row(s, "lambda1 within the shock (3/51)", "3/51", l_in))
    rows.append(_row(s, "lambda1 outside the shock", "3", l_out))
    rows.append(_row(s, "Q_s within the shock", "8.529", _qs(l_in, 1.0)))
    rows.append(_row(s, "Q_s outside the shock", "1.667", _qs(l_out, 1.0)))
    eps = 1 / (50 * math.sqrt(2))
    rows.append(
        _row(
            s,
            "Q_s within the shock, Lemma 3.2 asymptotic 1/(sqrt2 theta eps)",
            "8.529",
            _qs(l_in, 1.0),
            approx=("1/(sqrt(2) theta eps), eps = 1/(50 sqrt 2)", 1 / (math.sqrt(2) * lf.theta * eps)),
            note="the lemma's form drops the 1/2 of qske: the asymptotic is (1 + alpha)/(2 theta) = 8.5, "
            "not alpha/theta = 16.7; the exact 8.529 is right",
        )
    )
    # 3.2.2: rho2 = 1 + 10 sum sech^2(25 (sqrt2 y' - m))
    lf2 = linear_features(periodic_shock(50.0), periodic_shock(10.0, 25.0), direction=(1, 1))
    s = "3.2.2"
    rows.append(_row(s, "theta2", "1.8", lf2.theta2, note="1.8 + O(exp(-25))"))
    rows.append(_row(s, "theta = theta1 theta2", "5.4", lf2.theta))
    q1 = [float(lf2.rho1(v)) for v in (0.0, L / 2)]
    assert lf2.rho2 is not None
    q2 = [float(lf2.rho2(v)) for v in (0.0, L / 2)]
    regions = [
        ("1. first feature alone", 0, 1, "15.31"),
        ("2. second feature alone", 1, 0, "9.19"),
        ("3. intersection of the features", 0, 0, "1.57"),
        ("4. outside both features", 1, 1, "1.13"),
    ]
    for name, i, j, printed in regions:
        l1, l2 = lf2.theta1 / q1[i], lf2.theta2 / q2[j]
        rows.append(_row(s, f"Q_s region {name}  (lambda1 = {l1:.6g}, lambda2 = {l2:.6g})", printed, _qs(l1, l2)))
    return rows


def radial_rows() -> list[dict]:
    rows = []
    s = "4.3"
    for a in (0.0, 0.25):
        for a1, a2 in ((10.0, 200.0), (50.0, 100.0)):
            sol = radial(rho_sech(a1, a2, a), 0.5, 0.5)
            tag = f"a={a:g}, (alpha1, alpha2)=({a1:g}, {a2:g})"
            ar = a1 / a2
            gamma_paper = ar if a == 0 else 2 * ar  # `gamar`
            theta_paper = (0.25 + gamma_paper) / 0.25  # `theteqn` with the paper's gamma
            l1b, l2b = sol.eigenvalues(np.array([0.5]))
            qs_b = float(_qs(l1b[0], l2b[0]))
            mx = sol.qs_max()
            if a == 0 and a1 == 10:
                th_p, qsb_p = "1.2", "61/60"
            elif a == 0:
                th_p, qsb_p = "3", "5/3"
            elif a1 == 10:
                th_p, qsb_p = "1.4", "1.05"
            else:
                th_p, qsb_p = "5", "2.6"
            rows.append(
                _row(
                    s,
                    f"theta [{tag}]",
                    th_p,
                    sol.theta,
                    approx=("theteqn with gamma of gamar", theta_paper),
                    note=f"exact gamma = {sol.gamma:.12g} (mass of f inside R*), gamar gives {gamma_paper:g}",
                )
            )
            rows.append(
                _row(
                    s,
                    f"Q_s at the boundary [{tag}]",
                    qsb_p,
                    qs_b,
                    approx=("boundthet (theta + 1/theta)/2", sol.boundary_values()["qs_thet"]),
                )
            )
            l10, l20 = sol.eigenvalues(np.array([0.0]))
            rows.append(_row(s, f"Q_s at the centre [{tag}]", "1", float(_qs(l10[0], l20[0]))))
            where = f"exact maximum at R = {mx['R']:.6g} (r = {mx['r']:.6g}), lambda1/lambda2 = {mx['stretch']:.4g}"
            if a == 0:
                est = qsmax_estimate(a1)
                printed = "1.9" if a1 == 10 else "6.8"
                rows.append(
                    _row(
                        s,
                        f"max Q_s [{tag}]",
                        printed,
                        mx["qs"],
                        approx=("qsmax (Q_s of QSbu at R = 2/sqrt(alpha2))", est),
                        note=where + f"; the paper places it near R = 2/sqrt(alpha2) = {2 / math.sqrt(a2):.4g}",
                        why="the paper's value is the estimate qsmax, not the maximum; the exact maximum is otmesh's",
                    )
                )
                if a1 == 50:
                    rows.append(_row("4.4", f"max Q_s of the radial solution [{tag}]", "6.5", mx["qs"], note=where))
                    rows.append(
                        _row(
                            s,
                            f"radial stretch lambda1/lambda2 at max Q_s [{tag}]",
                            "13",
                            mx["stretch"],
                            note="the paper rounds 13.6 from qsmax; the exact stretch is at the exact maximum",
                        )
                    )
                    rows.append(
                        _row(
                            s,
                            f"lambda at the centre, sqrt(theta/rho(0)) ~ 1/4 [{tag}]",
                            "0.25",
                            float(l10[0]),
                            approx=("sqrt(3/51)", math.sqrt(3 / 51)),
                            loose=0.05,
                            note="the paper: 'approximately sqrt(3/51) ~ 1/4 the size'",
                        )
                    )
            else:
                printed = "3.1" if a1 == 10 else "5.1"
                qa = float(sol._skew_of_R(np.array([a]))[0][0])
                if a1 == 10:
                    rows.append(_row(s, f"Q_s at R = a [{tag}]", "3.1", qa))
                    rows.append(
                        _row(
                            s,
                            f"max Q_s [{tag}] (paper: at R = a)",
                            printed,
                            mx["qs"],
                            note=where,
                            why="the maximum is not at R = a but slightly inside the ring, where Q_s = "
                            f"{mx['qs']:.4g} > Q_s(a) = {qa:.4g}",
                        )
                    )
                else:
                    rows.append(
                        _row(s, f"max Q_s [{tag}] (paper: just outside the ring)", printed, mx["qs"], note=where)
                    )
                    rows.append(
                        _row(
                            s,
                            f"inner scale sqrt(theta) ~ sqrt 5 [{tag}]",
                            "2.236",
                            float(l10[0]),
                            approx=("sqrt(theta)", math.sqrt(sol.theta)),
                            loose=0.01,
                            note="exactly sqrt(theta/rho(0)), rho(0) = 1 + 50 sech^2(6.25) = 1.00075",
                        )
                    )
    return rows


def paper_tables() -> list[dict]:
    """All rows: sections 3.2.1, 3.2.2, 4.3 (and 4.4's radial maximum)."""
    return linear_rows() + radial_rows()


def format_table(rows: list[dict]) -> str:
    """A plain-text table: section, quantity, paper, exact, approximation, verdict."""
    lines = []
    head = f"{'sec':6} {'quantity':64} {'paper':>8} {'exact (otmesh)':>17} {'approximation':>14}  verdict"
    lines.append(head)
    lines.append("-" * len(head))
    for r in rows:
        ap = "" if r["approximation"] is None else f"{r['approximation']['value']:.6g}"
        lines.append(
            f"{r['section']:6} {r['quantity'][:64]:64} {r['paper']:>8} {r['exact']:17.12g} {ap:>14}  {r['verdict']}"
        )
        if r["approximation"] is not None:
            lines.append(f"{'':6}   approximation: {r['approximation']['formula']}")
        if r["note"]:
            lines.append(f"{'':6}   note: {r['note']}")
    return "\n".join(lines)
