import os

import matplotlib
from hypothesis import settings

matplotlib.use("Agg")  # tests never need a screen

# CI must be reproducible: the same examples every run (a local run explores anew).
settings.register_profile("ci", derandomize=True, deadline=None)
if os.environ.get("CI"):
    settings.load_profile("ci")
