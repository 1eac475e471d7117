"""Hypothesis profiles of the fuzz suite (issue 10).

``ci`` (the default) is derandomised, so every run tries the same cases and a failure is
reproducible from the log; its example counts keep the whole folder under a minute on two
cores. ``explore`` draws new random cases and many more of them, for a campaign by hand::

    HYPOTHESIS_PROFILE=explore python -m pytest tests/fuzz

Neither profile keeps a database (no ``.hypothesis`` folder in the work tree), and neither
shrinks: a failing case is reported as drawn (the tests name each class's minimal example
with ``@example``), so a class under repair costs one failing run, not a shrinking search.
"""

import os

from hypothesis import HealthCheck, Phase, settings

_COMMON = dict(
    database=None,
    deadline=None,  # each case has its own wall-clock alarm (fuzzing.run_cli)
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    suppress_health_check=(HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                           HealthCheck.filter_too_much),
    print_blob=False,
)

settings.register_profile("ci", derandomize=True, **_COMMON)
settings.register_profile("explore", derandomize=False, max_examples=500, **_COMMON)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
