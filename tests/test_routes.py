"""The drivers of anguilla.stepper: every stored number survives a change to the stepper."""
import warnings
from pathlib import Path

import pytest

from anguilla.collection import cache, reproduce, sweep
from anguilla.simulator import routes

DATA = Path(__file__).resolve().parent.parent / "data"


@pytest.mark.parametrize("name", sorted(p.stem for p in DATA.glob("*.json")))
def test_the_first_row_of_every_cached_sweep_recomputes_as_stored(name):
    # the reproduction's comparison (physical fields to 1e-9 relative, residuals against their
    # scales); when the stepper was opened (actuation and forcing protocols, records) every one
    # of these rows came out bit-identical to the old kernel's, and within 1e-11 of data/
    meta, stored = cache.load(name)
    fn = cache.resolve_function(meta["function"])
    row = stored.rows[0]
    params = {k: row[k] for k in stored.parameters}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the coarse rods of Fig. 15 warn by design
        fresh = {**params, **fn(**params), "error": None}
    comparison = reproduce.compare_tables([fresh], [row], sweep.residual_scales(fn))
    assert comparison.ok, comparison


def test_the_richardson_step_reads_the_schemes_order():
    assert routes.SBDF2_ORDER == 2 and all(s.order == 2 for s in routes.SCHEMES.values())
