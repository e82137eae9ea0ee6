import os
import sys

import matplotlib
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# the tests live in folders named like the package's layers; their shared helpers
# (strategies.py, axisym_reference.py, api_calls.py) live here
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

settings.register_profile(
    "dev", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "ci",
    max_examples=60,
    deadline=None,
    derandomize=True,
    database=None,  # no replay of examples saved by earlier local runs: the same run everywhere
    suppress_health_check=[HealthCheck.too_slow],
)
# CI and the README's test command run the derandomized profile: the same examples every
# time. HYPOTHESIS_PROFILE=dev explores new random examples (how rare refusals are found).
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
