"""The tolerance prior: how far the real robot may be from nominal (`--errors L,A[,gain][,compliance]`,
the experiment's `prior`; default kinident.io.quantities.DEFAULT_PRIOR), used three ways.

1. In the fit (a maximum a posteriori step). Each estimated robot parameter j gets one more
   residual row, Δφ_j / e_j, with e_j the prior size of its unit kind, weighted like a data row
   whose noise is σ (the measurement noise, stated or estimated): the cost is
   Σ (r_i/σ_i)² + Σ (Δφ_j/e_j)², so that directions the data barely see stay near nominal —
   the posterior mean of a Gaussian prior and Gaussian noise, never worse than nominal in
   expectation when the prior is right. A carrier of a regrouping ("D2 carries D2 + D3") stands
   for the combination: its prior variance is e_j² + Σ b_k²·e_k² (flat when it carries one of the
   setup's parameters: D1 carries D1 + base_z of a tracker frame).
2. Beyond it: a correction of more than BEYOND·e_j is reported (a wrong rod, wrong units, a
   wrong tool or the data in another frame, not a robot's tolerance).
3. In the prediction (design/accuracy.py): the parameters the method cannot see, held at
   nominal, leave an error whose size the prior gives.

The measurement setup has no prior (flat): the tracker frame and the marker (`--base free`,
`--tool free`), the hinge placement and the handle of a door loop, the method's own unknowns
(points, plane). Gains and compliances get one only when their size is given.
"""
from __future__ import annotations

import numpy as np

from ..model import Family, Unit

BEYOND = 10.0  # × the prior size: a correction this large is not a tolerance


def carrier_sizes(exp, est) -> np.ndarray:
    """Prior sd of the estimated parameters, a carrier standing for its combination."""
    e = exp.prior_sd(est.names)
    pos = {nm: k for k, nm in enumerate(est.names)}
    for g in est.regroupings:
        k = pos.get(g.carrier.name)
        if k is None or not np.isfinite(e[k]):
            continue
        extra = exp.prior_sd([p.name for p, _ in g.carried])
        b = np.array([b for _, b in g.carried])
        # a carrier of the setup's parameter (D1 carries D1 + base_z of a tracker frame) has its flat prior
        e[k] = float(np.sqrt(e[k] ** 2 + np.sum((b * extra) ** 2))) if np.all(np.isfinite(extra)) else np.inf
    return e


def beyond_prior(names, delta, sizes) -> list[tuple[str, float, float]]:
    """(name, correction SI, prior sd) of the corrections beyond BEYOND × their prior."""
    return [(nm, float(d), float(e)) for nm, d, e in zip(names, delta, sizes)
            if np.isfinite(e) and abs(d) > BEYOND * e]


def likely_cause(exp, names) -> str:
    """The usual reasons a correction is far beyond any tolerance, for the parameters named."""
    fams = {exp.model.parameter(nm).family for nm in names}
    lengths = [nm for nm in names if exp.model.parameter(nm).unit is Unit.LENGTH]
    causes = []
    if exp.method.observes.__name__ == "JointReadings" and lengths:
        causes.append("the rod or the tip (is the robot file's last offset already the tip? --rod)")
    if lengths:
        causes.append("the units (a file in mm read as m, or inches)")
    if Family.TOOL in fams or Family.BASE in fams:
        causes.append("the tool or the data's frame")
    else:
        causes.append("the data's frame or the joint zeros (--angles, the joint order)")
    return "; ".join(causes)


__all__ = ["BEYOND", "beyond_prior", "carrier_sizes", "likely_cause"]
