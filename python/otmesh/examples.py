"""The paper's worked examples, end to end (used by ``otmesh figures`` and the README gallery).

:func:`sinusoid_example` is section 5.1's Example 1: rho = 1 + alpha1 sech^2(alpha2 |Psi|),
Psi = y - 0.2 sin(2 pi (x + 0.5)) on [-1/2, 1/2]^2, periodic in x and Neumann in y.
"""

from __future__ import annotations

import numpy as np

from . import densities, prediction
from .solver import solve

__all__ = ["sinusoid_psi", "sinusoid_example"]


def sinusoid_psi(x, y, amplitude=0.2):
    """Psi = y - amplitude sin(2 pi (x + 0.5)) (`sin`).

    Parameters
    ----------
    x, y : array_like
        Coordinates.
    amplitude : float
        The sine's amplitude.

    Returns
    -------
    numpy.ndarray
        Psi at the points (the feature is Psi = 0).

    Examples
    --------
    >>> from otmesh.examples import sinusoid_psi
    >>> round(float(sinusoid_psi(0.0, 0.2)), 12)
    0.2
    """
    return np.asarray(y) - amplitude * np.sin(2 * np.pi * (np.asarray(x) + 0.5))


def sinusoid_example(alpha1=50.0, alpha2=50.0, n=60, a=0.25, x1=0.18, x2=0.32, straight_halfwidth=0.07):
    """Solve section 5.1's Example 1 and compare J with J~ (straight parts) and J^ (curved parts).

    Parameters
    ----------
    alpha1, alpha2 : float
        The density's height and sharpness: (20, 100) and (50, 50) in the paper.
    n : int
        Nodes per axis (the paper's 60 x 60).
    a : float
        Radius of curvature used for J^ (the paper's a = 0.25, an average along the curved part).
    x1, x2 : float
        The curved parts are x1 < |x| < x2 (the paper's 0.18, 0.32), centred on the crest
        (-0.25, 0.2) and the trough (0.25, -0.2) with centres of curvature a below / above them.
    straight_halfwidth : float
        The straight parts are within this distance in x of the inflections x = -0.5, 0, 0.5.

    Returns
    -------
    dict with the mesh ``m``, predictions ``linear`` and ``curved`` (J^ from the crest or trough
    circle, whichever is nearer), boolean masks ``straight`` and ``curvedmask`` over the feature's
    core (rho >= 1 + alpha1/2), the comparisons ``straight_vs_linear``, ``curved_vs_curved``,
    ``curved_vs_linear`` (Comparison objects) and their summaries under ``numbers``.

    Examples
    --------
    >>> from otmesh.examples import sinusoid_example
    >>> r = sinusoid_example(n=33)
    >>> sorted(r)[:3], r['m'].converged
    (['curved', 'curved_vs_curved', 'curved_vs_linear'], True)
    """
    rho = densities.sinusoid(alpha1, alpha2, 0.2)
    m = solve(rho, n=n, domain=((-0.5, 0.5), (-0.5, 0.5)), bc=("periodic", "neumann"))
    lin = prediction.predict_linear(m, sinusoid_psi)
    crest = prediction.predict_curved(m, (-0.25, 0.2 - a), a, alpha=(alpha1, alpha2))
    trough = prediction.predict_curved(m, (0.25, -0.2 + a), a, alpha=(alpha1, alpha2))
    use_crest = (m.x < 0)[..., None]
    curved = prediction.Prediction(
        np.where(use_crest[..., 0], crest.lambda1, trough.lambda1),
        np.where(use_crest[..., 0], crest.lambda2, trough.lambda2),
        np.where(use_crest, crest.e1, trough.e1),
        np.where(use_crest, crest.e2, trough.e2),
        "curved",
        m,
    )
    core = rho(m.x, m.y) >= 1 + 0.5 * alpha1
    ax_ = np.abs(m.x)
    straight = core & (np.minimum(np.abs(m.x), 0.5 - np.abs(m.x)) < straight_halfwidth)
    curvedmask = core & (ax_ > x1) & (ax_ < x2)
    out = {
        "m": m,
        "linear": lin,
        "curved": curved,
        "straight": straight,
        "curvedmask": curvedmask,
        "straight_vs_linear": prediction.compare(m, lin, straight),
        "curved_vs_curved": prediction.compare(m, curved, curvedmask),
        "curved_vs_linear": prediction.compare(m, lin, curvedmask),
    }
    out["numbers"] = {
        "alpha1": alpha1,
        "alpha2": alpha2,
        "n": n,
        "theta": m.theta,
        "residual": m.residual,
        "straight_vs_linear": out["straight_vs_linear"].summary(),
        "curved_vs_curved": out["curved_vs_curved"].summary(),
        "curved_vs_linear": out["curved_vs_linear"].summary(),
    }
    return out
