"""The claim ledger: the article's quantitative statements, one registered function each.

Every function recomputes one statement of the article with
:mod:`clarinet_core` and is registered with :func:`claim`, which gives it
its id and the article section beside the code; the ledger's order is the
order of the ids (the article's order).  The only values typed in are the
article's own printed values (``article_value``, as printed) and the
printed formulas being checked (Eqs. (43)–(45), (35), (40) of the article); every
``computed`` value and every ``verdict`` is computed.

The simulations behind the claims come from :mod:`clarinet_core.experiments.cases`
(computed once, shared with the figures and the chapters); the tables and
the summary text are rendered by :mod:`clarinet_core.book.ledger`.

Submodules, by part of the article:

* :mod:`.static_and_envelope` — C01–C10 (§2.2–§3.2, App. C);
* :mod:`.precision` — C11–C14 (§3.2, Fig. dyn_bif_digramArtRecNo);
* :mod:`.examples` — C15–C21, C25 (§4, §5.1–5.2, §6);
* :mod:`.noise` — C22–C24, C26 (§5.3);
* :mod:`.appendix` — C27–C32 (App. B–D) and the printed formulas under test.

The chapters beyond the article add rows of part ``"beyond"`` (ids A.., L..,
T..), registered with :func:`whole_claim` in :mod:`clarinet_core.book.claims.attacks`,
:mod:`clarinet_core.book.claims.losses` and :mod:`clarinet_core.book.claims.timedomain`;
there "reproduced" means the book's result agrees with a reference computed apart
from the code under test.

Every row has a kind (``"reproduction"``, ``"consistency"``, ``"measured"``) and a
tolerance with its basis, from one table written before the comparisons
(:mod:`.tolerances`).  Verdicts: ``"reproduced"``, ``"differs"``, ``"cannot be
checked"``, and ``"measured"`` for rows of kind measured.
"""
from clarinet_core.book.claims._registry import (CONSISTENCY, DIFFERS, KIND_MEASURED,
                                                 KINDS, MEASURED, NOT_CHECKABLE, PARTS,
                                                 REPRODUCED, REPRODUCTION, VERDICTS,
                                                 Claim, all_claims, claim, get,
                                                 kind_counts, registry, summary_counts,
                                                 whole_claim)
from clarinet_core.book.claims.tolerances import (FROM_DATA, TOLERANCES, Tolerance,
                                                  tolerance)  # noqa: F401
from clarinet_core.book.claims.static_and_envelope import *  # noqa: F401,F403
from clarinet_core.book.claims.precision import *  # noqa: F401,F403
from clarinet_core.book.claims.examples import *  # noqa: F401,F403
from clarinet_core.book.claims.noise import *  # noqa: F401,F403
from clarinet_core.book.claims.appendix import *  # noqa: F401,F403
from clarinet_core.book.claims.appendix import (eq16_vs_eq18, phi2_printed_vs_series,
                                                phi_closed_forms,
                                                phi_closed_forms_max_difference)

#: the claim functions of the article, in its order (from the registry)
CLAIM_FUNCTIONS = list(registry("article").values())

# The rows of the chapters beyond the article register themselves on import
# (part "beyond"); their cases are computed when a row is, by the experiments layer.
from clarinet_core.book.claims import attacks as claims_attacks
from clarinet_core.book.claims import losses as claims_losses
from clarinet_core.book.claims import timedomain as claims_timedomain

__all__ = ["Claim", "REPRODUCED", "DIFFERS", "NOT_CHECKABLE", "MEASURED", "VERDICTS",
           "REPRODUCTION", "CONSISTENCY", "KIND_MEASURED", "KINDS", "TOLERANCES",
           "Tolerance", "FROM_DATA", "tolerance", "kind_counts", "PARTS", "claim",
           "whole_claim", "registry", "get", "all_claims", "summary_counts", "CLAIM_FUNCTIONS",
           "phi_closed_forms", "phi_closed_forms_max_difference", "phi2_printed_vs_series",
           "eq16_vs_eq18"] + [f.__name__ for f in CLAIM_FUNCTIONS]
