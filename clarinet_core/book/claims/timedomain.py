"""Ledger rows of the chapter "The map and a real simulator" (openwind).

Each ``claim_T*`` recomputes one statement of the chapter with
:mod:`clarinet_core.experiments.openwind` (openwind runs, cached on disk; the studies are
the named cases ``openwind_*`` of :mod:`clarinet_core.experiments.cases`) and returns a
:class:`clarinet_core.book.claims.Claim`.  These are statements of the book, not
of the article (``article_value`` is empty), except where the article's
Discussion is cited.  Nothing is typed in: every number comes from the runs.

Tolerance: 0.005 in γ, a resolution chosen for the comparison (basis in
:data:`clarinet_core.book.claims.TOLERANCES`).  An openwind onset is called converged
only when the last refinement of the mesh moves it by less than a tenth of that
(:func:`clarinet_core.experiments.cases.openwind_converged`); otherwise the row cannot
be checked and says what the sequence shows.
"""
from __future__ import annotations

import math

from clarinet_core.experiments import cases as X
from clarinet_core.book.claims._registry import (DIFFERS, NOT_CHECKABLE, REPRODUCED,
                                                 Claim, whole_claim)
from clarinet_core.book.claims.tolerances import tolerance

__all__ = ["TOL_GAMMA", "claim_T01", "claim_T02", "claim_T03", "claim_T04",
           "claim_T05", "claim_T06", "claim_T07", "claim_T08", "worst_error",
           "CLAIM_FUNCTIONS", "all_claims"]

#: accepted difference of onset γ (the tolerance table's, rows T01–T08)
TOL_GAMMA = tolerance("T01")
_SECTION = "Chapter 'The map and a real simulator'"


def _sequence_text(cv):
    return ", ".join(f"({'auto' if l is None else f'{l:g} m'}, {o}) {v:.4f}"
                     for l, o, v in zip(cv["l_ele"], cv["order"], cv["onset"]))


def _start_text(rise):
    if rise == 0:
        return "The mouth pressure steps to γ_0 at t = 0, in openwind and in the map"
    return (f"The mouth pressure rises from 0 to γ_0 in {rise:g} round trip, in openwind "
            "and in the map")


def _convergence_claim(cid, eps):
    d = X.openwind_convergence()
    cv = X.openwind_converged(d, eps, TOL_GAMMA)
    ref = d["maps"][eps]
    diff = cv["onset_finest"] - ref["onset_signal"]
    if cv["converged"]:
        verdict = REPRODUCED if abs(diff) <= TOL_GAMMA else DIFFERS
        status = (f"converged: the last refinement moves the onset by {cv['last_step']:+.5f}, "
                  f"less than {cv['limit']:g}")
    else:
        verdict = NOT_CHECKABLE
        status = (f"not converged: the last refinement moves the onset by "
                  f"{cv['last_step']:+.4f}, more than {cv['limit']:g}, so the finest mesh's "
                  f"difference from the map is no test of the map")
    return Claim(
        id=cid, section=_SECTION + ", convergence",
        statement=(f"Lossless, perfectly open bore with a quasi-static reed: openwind's onset "
                   f"(|p| > 0.2), on a mesh refined until converged, matches the map's within "
                   f"{TOL_GAMMA} in γ, ε = {eps:g}"),
        article_value="", computed=round(diff, 4),
        verdict=verdict, tolerance=TOL_GAMMA,
        note=(f"onset on the meshes (element length, order), coarse to fine: "
              f"{_sequence_text(cv)}; {status}. Map γ = {ref['onset_signal']:.4f} "
              f"(article's γ_dt = {ref['gamma_dt']:.4f}). {_start_text(ref['rise'])}"),
        details={"convergence": cv, "map": ref["onset_signal"], "diff": diff})


@whole_claim("T01", _SECTION)
def claim_T01():
    """Converged lossless openwind matches the map's onset, ε = 0.01."""
    return _convergence_claim("T01", 0.01)


@whole_claim("T02", _SECTION)
def claim_T02():
    """Lossless openwind against the map's onset, ε = 0.005 (if the mesh converges)."""
    return _convergence_claim("T02", 0.005)


@whole_claim("T03", _SECTION)
def claim_T03():
    """openwind's default mesh shortens the bifurcation delay (dispersion)."""
    d = X.openwind_convergence()
    row = [r for r in d["rows"] if r["eps"] == 0.01 and r["mesh"] == "default"][0]
    ok = row["diff"] < -TOL_GAMMA
    return Claim(
        id="T03", section="§6 (Discussion: dispersion of the reflection function)",
        statement=("With openwind's automatic mesh the numerical dispersion of the bore "
                   "shortens the bifurcation delay: the onset comes earlier than the map's "
                   "(ε = 0.01)"),
        article_value="", computed=round(row["diff"], 4),
        verdict=REPRODUCED if ok else DIFFERS, tolerance=TOL_GAMMA,
        note=(f"default mesh ({row['n_dof']} degrees of freedom): γ = {row['onset']:.4f}; "
              f"map: γ = {d['maps'][0.01]['onset_signal']:.4f}"),
        details={"row": row})


def _effect_claim(cid, effect, what):
    d = X.openwind_bore()
    j = list(d["eps"]).index(0.01)
    on = float(d["onset"][effect][j])
    base = float(d["onset_map"][j])
    shift = on - base
    ok = abs(shift) <= TOL_GAMMA
    note = (f"onset γ = {on:.4f} against {base:.4f} for the map (same criterion; "
            f"openwind's lossless bore {d['onset']['lossless'][j]:.4f}, article's "
            f"γ_dt = {d['gamma_dt'][j]:.4f}); onset at ε = "
            + ", ".join(f"{e:g}: {v:.3f}" for e, v in zip(d["eps"], d["onset"][effect])))
    verdict = REPRODUCED if ok else DIFFERS
    if effect in d["lam"]:
        lam = d["lam"][effect]
        note += (f". Effective λ = {lam['lambda']:.4f} from the first impedance peak "
                 f"(|Z_1|/Z_c = {lam['Z1']:.1f}); static threshold with that λ: "
                 f"{d['gamma_st_lossy'][effect]:.4f}")
        lossy = X.openwind_bore_lossy(**X.case("openwind_bore_lossy"))
        if effect in lossy["effects"]:
            note += (f"; the lossy map with that λ starts at γ = "
                     f"{lossy['lossy'][effect]['map'][j]:.4f} (row T08)")
    conv = X.openwind_converged(X.openwind_convergence(), 0.01, TOL_GAMMA)
    P = d["runs"][(effect, 0.01)].params
    note += (f". These runs use the mesh ({P.l_ele:g} m, {P.order}); without the effects its "
             f"onset at "
             f"ε = 0.01 is {d['onset']['lossless'][j] - conv['onset_finest']:+.4f} from the "
             f"finest mesh's")
    return Claim(
        id=cid, section=_SECTION + ", clarinet-like bore",
        statement=(f"With {what} switched on, openwind's onset stays within {TOL_GAMMA} in γ "
                   f"of the lossless map's onset (the article's model; same criterion, "
                   f"ε = 0.01)"),
        article_value="", computed=round(shift, 4), verdict=verdict,
        tolerance=TOL_GAMMA, note=note,
        details={"onset": on, "lossless": base})


@whole_claim("T04", _SECTION)
def claim_T04():
    """Visco-thermal losses (diffusive representation)."""
    return _effect_claim("T04", "losses", "visco-thermal losses")


@whole_claim("T05", _SECTION)
def claim_T05():
    """Unflanged radiating end."""
    return _effect_claim("T05", "radiation", "an unflanged radiating end")


@whole_claim("T06", _SECTION)
def claim_T06():
    """openwind's clarinet reed dynamics."""
    return _effect_claim("T06", "reed", "openwind's clarinet reed (κ, ω_r, Q)")


@whole_claim("T07", _SECTION)
def claim_T07():
    """All three effects together."""
    c = _effect_claim("T07", "all", "losses, radiation and reed dynamics together")
    if not math.isfinite(c.computed):
        c.verdict = NOT_CHECKABLE
    return c


def worst_error(errors, tol=TOL_GAMMA):
    """The largest error in absolute value (signed) and its verdict.

    ``errors``: openwind's onset minus an approximation's, one per ε.  The
    verdict is REPRODUCED when every :math:`|error|` <= ``tol``, DIFFERS otherwise,
    NOT_CHECKABLE when an onset is missing (NaN).

    Returns
    -------
    (worst, verdict)
    """
    errs = [float(e) for e in errors]
    if not errs or not all(math.isfinite(e) for e in errs):
        return math.nan, NOT_CHECKABLE
    worst = max(errs, key=abs)
    return worst, (REPRODUCED if abs(worst) <= tol else DIFFERS)


def _step_unconverged(eps_values):
    """The ε of ``eps_values`` where the lossless onset after a step at t = 0 (the
    start of the bore runs) is not converged by the rule of
    :func:`clarinet_core.experiments.cases.openwind_converged`, with the last
    refinement: ``[(eps, last_step), ...]`` (the meshes of
    :func:`clarinet_core.experiments.cases.openwind_start`)."""
    st = X.openwind_start()
    rows = [{**r, "onset": r["onset_step"]} for r in st["rows"]]
    out = []
    for x in eps_values:
        if x in st["eps"]:
            cv = X.openwind_converged({"rows": rows}, x, TOL_GAMMA, sequence=st["meshes"])
            if not cv["converged"]:
                out.append((x, cv["last_step"]))
    return out


@whole_claim("T08", _SECTION)
def claim_T08():
    """The lossy map and theory at the effective λ against openwind with losses."""
    d = X.openwind_bore_lossy(**X.case("openwind_bore_lossy"))
    e = "losses"
    err, sh = d["error"][e], d["shift"][e]
    worst, verdict = worst_error(err["lossy_map"])
    eps = list(d["eps"])
    j = eps.index(0.01)

    def per_eps(a):
        return ", ".join(f"{x:g}: {v:+.4f}" for x, v in zip(eps, a))

    note = (f"λ = {d['lam'][e]:.4f}. openwind's onset minus: the lossy map "
            f"({per_eps(err['lossy_map'])}), the lossless map "
            f"({per_eps(err['lossless_map'])}), the lossy theory's γ_dt(λ) "
            f"({per_eps(err['lossy_theory'])}), the lossless γ_dt "
            f"({per_eps(err['lossless_theory'])}), the lossy predicted envelope "
            f"reaching 0.1 ({per_eps(err['lossy_pred'])}). Shift from the lossless bore "
            f"at ε = 0.01: openwind {sh['openwind'][j]:+.4f}, lossy map "
            f"{sh['map'][j]:+.4f}, lossy theory γ_dt(λ) - γ_dt(1) {sh['theory'][j]:+.4f}. "
            "The single λ of the first resonance is frequency-independent; openwind's "
            "losses grow with frequency and shift the resonances (dispersion)")
    unconverged = _step_unconverged(eps)
    if unconverged:
        note += (". Caution: these runs start with a step of the mouth pressure at t = 0, and "
                 "after a step the lossless mesh refinement is not converged at ε = "
                 + ", ".join(f"{x:g} (last refinement {v:+.4f})" for x, v in unconverged)
                 + ", so openwind's onsets there carry a discretisation error of unknown size "
                 "(the chapter's study of the start; rows T01 and T02 converge after a smooth "
                 "rise)")
    return Claim(
        id="T08", section=_SECTION + ", clarinet-like bore",
        statement=("With the effective λ of the first impedance peak, the lossy map gives "
                   f"openwind's onset with visco-thermal losses within {TOL_GAMMA} in γ "
                   "at every ε of the chapter ("
                   + ", ".join(f"{x:g}" for x in eps) + ")"),
        article_value="", computed=round(worst, 4) if math.isfinite(worst) else worst,
        verdict=verdict, tolerance=TOL_GAMMA, note=note,
        details={"error": err, "shift": sh, "lam": d["lam"][e]})


#: the claim functions of the chapter on openwind (T01–T08), in order
CLAIM_FUNCTIONS = (claim_T01, claim_T02, claim_T03, claim_T04, claim_T05,
                   claim_T06, claim_T07, claim_T08)


def all_claims():
    """Every claim of this module, in order."""
    return [f() for f in CLAIM_FUNCTIONS]
