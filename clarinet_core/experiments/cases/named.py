"""The table of named cases: :data:`CASES`, the parameters of every named
case of the book (the article's values as defaults), and :func:`case`.

Every case function of :mod:`clarinet_core.experiments.cases` takes the
parameters of its entry as its defaults; the chapters, the figures and the
ledger name a case here instead of repeating its numbers.
"""
from __future__ import annotations

from types import MappingProxyType

__all__ = ["CASES", "case"]


def _freeze(d):
    return MappingProxyType(dict(d))


#: The article's named cases — parameters exactly as used by the book.
CASES = _freeze({
    "zoom1": _freeze(dict(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0, digits=60)),
    "dyn_bif": _freeze(dict(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0,
                            digits=(12, 45, 200))),
    "sim06": _freeze(dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                          digits=60, order=8)),
    "sim09": _freeze(dict(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9,
                          digits=60, order=8)),
    # the same two cases under the names the chapters show (the article's
    # LaTeX labels sim06 / sim09 mean nothing to its reader: Figs. 7 and 8)
    "interruption_below": _freeze(dict(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6,
                                       digits=60, order=8)),
    "interruption_near": _freeze(dict(zeta=0.5, eps=0.005, gamma0=1e-4, x0=0.5, gamma_M=0.9,
                                      digits=60, order=8)),
    "sim_noise": _freeze(dict(zeta=0.5, eps=0.01, gamma0=0.1, x0=0.5, sigma=1e-4,
                              gamma_end=0.98, n_runs=1000, seed=2015)),
    "transient_vs_eps": _freeze(dict(zeta=0.5, gamma_M=0.5, gamma0=1e-4, x0=0.5,
                                     digits=40,
                                     M_values=(250, 170, 120, 80, 50, 35, 25))),
    "n_lin_grid": _freeze(dict(zeta=0.5, gamma_M=0.6,
                               gamma0s=(1e-4, 0.02, 0.05, 0.1, 0.2),
                               eps_values=(0.002, 0.005, 0.01, 0.02),
                               x0s=(-0.5, 0.0, 0.5))),
    "precision_vs_noise": _freeze(dict(zeta=0.5, eps=1e-3, gamma0=0.0, x0=0.0,
                                       levels=(5, 12), n_runs=100, seed=7)),
    # the atlas's ε <= 1e-2 rows with thresholds interpolated to the crossing
    # (ledger row A07): the atlas's parameters and grid values, an ensemble of its own
    "atlas_interpolated": _freeze(dict(eps_values=(1e-3, 2.154e-3, 4.642e-3, 1e-2),
                                       sigma_values=(1e-15, 7.197e-14, 5.179e-12, 3.728e-10,
                                                     2.683e-8, 1.931e-6, 1.389e-4),
                                       n_runs=100, seed=2026, zeta=0.5, gamma0=0.1, x0=0.5,
                                       gamma_end=0.95)),
    "series_terms": _freeze(dict(gamma=0.5, zeta=0.5, order=65,
                                 eps_values=(0.1, 0.05, 0.01, 0.001))),
    # beyond the article (1): losses, the article's cases with a loss factor λ
    "lossy_dyn_bif": _freeze(dict(zeta=0.5, lam=0.95, eps=1e-3, gamma0=0.0, x0=0.0,
                                  digits=(12, 45, 200))),
    "lossy_sim06": _freeze(dict(zeta=0.5, lam=0.95, eps=0.01, gamma0=1e-4, x0=0.5,
                                gamma_M=0.6, digits=60)),
    "lossy_sim09": _freeze(dict(zeta=0.5, lam=0.95, eps=0.005, gamma0=1e-4, x0=0.5,
                                gamma_M=0.9, digits=60)),
    "lossy_onset_table": _freeze(dict(zeta=0.5, eps=1e-3, gamma0=0.0,
                                      lams=(1.0, 0.98, 0.95, 0.9), digits=200)),
    "lossy_static_diagram": _freeze(dict(zeta=0.5, lam=0.9, gamma_max=2.5)),
    # beyond the article (2): openwind.  The bore study uses the "medium"
    # mesh, whose lossless onset at ε = 0.01 is close to the finest mesh's
    # (convergence table) at a tenth of the cost; the reed study the "fine"
    # one: openwind's time step follows the bore's mesh (CFL), and the medium
    # mesh's (1.9e-5 s) does not resolve a 20 kHz reed (ω_r dt = 2.4), the
    # fine mesh's (3.8e-6 s) does (ω_r dt = 0.48).
    "openwind_convergence": _freeze(dict(
        eps_values=(0.01, 0.005),
        meshes=("coarse", "default", "medium", "fine", "finer", "converged"),
        zeta=0.5, gamma0=0.1, gamma_end=0.75, rise=0.1)),
    # the convergence study and the stiff reed start with a smooth rise of the mouth
    # pressure (RISE_ROUND_TRIPS of time_signals); the start study repeats the finer
    # meshes with a step at t = 0: at ε = 0.005 the step leaves the onset
    # mesh-dependent, at ε = 0.01 it does not.  The other openwind studies keep the
    # step at t = 0.
    "openwind_start": _freeze(dict(eps_values=(0.01, 0.005),
                                   meshes=("fine", "finer", "converged"),
                                   zeta=0.5, gamma0=0.1, gamma_end=0.75, rise=0.1, at=0.4)),
    "openwind_stiff_reed": _freeze(dict(eps=0.01, freq=60e3, zeta=0.5, gamma0=0.1,
                                        mesh="converged", gamma_end=0.75, rise=0.1)),
    "openwind_reed": _freeze(dict(freqs=(20e3, 8e3, 4e3, 2e3), qs=(0.5, 2.0, 6.0), eps=0.01,
                                  zeta=0.5, gamma0=0.1, mesh="fine", gamma_end=0.75)),
    "openwind_bore": _freeze(dict(eps_values=(0.02, 0.01, 0.005),
                                  effects=("lossless", "losses", "radiation", "reed", "all"),
                                  zeta=0.5, gamma0=0.1, mesh="medium", gamma_end=0.8)),
    # the lossy map and the lossy theory, with the effective λ of each bore
    # (ledger row T08): the openwind runs of "openwind_bore"
    "openwind_bore_lossy": _freeze(dict(eps_values=(0.02, 0.01, 0.005),
                                        effects=("losses", "all"),
                                        zeta=0.5, gamma0=0.1, mesh="medium", gamma_end=0.8)),
    # beyond the article (3): realistic attacks (an exponential attack against
    # the ramp of the same γ_M; onset against τ; the chapter's closing case)
    # and the threshold atlas of the book's build (7 ε × 8 σ, 50 runs a point)
    "attack_comparison": _freeze(dict(zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0, digits=200,
                                      sigma=0.0, seed=1, noise_on="gamma")),
    "lossy_attack_comparison": _freeze(dict(zeta=0.5, lams=(1.0, 0.97), gamma_M=0.8,
                                            tau=300.0, x0=0.0, digits=200)),
    "threshold_vs_tau": _freeze(dict(taus=(30, 50, 80, 120, 200, 300, 500, 800), zeta=0.5,
                                     gamma_M=0.8, x0=0.0, digits=(200, 12))),
    "closing_numbers": _freeze(dict(zeta=0.5, gamma_M=0.8, tau=300.0, x0=0.0,
                                    digits=(200, 12))),
    "threshold_atlas": _freeze(dict(n_eps=7, n_sigma=8, n_runs=50, seed=2026, zeta=0.5,
                                    gamma0=0.1, x0=0.5, noise_on="x")),
})


def case(name):
    """The parameters of a named case of :data:`CASES`, as a new dict."""
    if name not in CASES:
        raise ValueError(f"case = {name!r} must be one of {sorted(CASES)}")
    return dict(CASES[name])
