"""The mesh-convergence rule of the openwind rows of the ledger.

:data:`MESH_SEQUENCE` (the refinement sequence, coarse to fine) and
:func:`openwind_converged`: an onset is converged when the last refinement
moves it by less than a tenth of the row's tolerance.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["openwind_converged", "MESH_SEQUENCE"]

#: the refinement sequence of the convergence study, coarse to fine (openwind's
#: automatic "default" mesh is not part of it: it is not a refinement of the others)
MESH_SEQUENCE = ("coarse", "medium", "fine", "finer", "converged")


def openwind_converged(conv, eps, tol, sequence=MESH_SEQUENCE):
    """Whether the onset at ``eps`` is converged by the rule of the ledger: the last
    refinement of ``sequence`` moves it by less than ``tol / 10``.

    Parameters
    ----------
    conv : dict
        :func:`~clarinet_core.experiments.cases.openwind_comparison.openwind_convergence`.
    eps : float
    tol : float
        The row's tolerance.
    sequence : tuple of str
        Mesh names, coarse to fine (each must be in ``conv``).

    Returns
    -------
    dict with ``meshes``, ``n_dof``, ``onset``, ``steps`` (onset differences between
    successive meshes), ``last_step``, ``limit`` (tol / 10), ``converged`` and
    ``onset_finest``.
    """
    rows = {r["mesh"]: r for r in conv["rows"] if r["eps"] == eps}
    missing = [m for m in sequence if m not in rows]
    if missing or len(sequence) < 2:
        raise ValueError(f"sequence = {sequence!r}: needs two meshes or more, all in the "
                         f"study at eps = {eps} (missing: {missing})")
    on = np.array([rows[m]["onset"] for m in sequence])
    steps = np.diff(on)
    last = float(steps[-1])
    return {"meshes": tuple(sequence), "n_dof": [rows[m]["n_dof"] for m in sequence],
            "l_ele": [rows[m]["l_ele"] for m in sequence],
            "order": [rows[m]["order"] for m in sequence],
            "onset": on, "steps": steps, "last_step": last, "limit": tol / 10,
            "converged": bool(math.isfinite(last) and abs(last) < tol / 10),
            "onset_finest": float(on[-1])}
