"""The measured constants of the cost models: ``constants.json`` beside this module (package
data), one section per model. What measures each, and the command that measures it again:
docs/benchmarks.md ("The cost constants"); ``tools/fit_resources.py --write`` rewrites the
linear section."""

import json
from functools import cache
from importlib import resources

FILE = "constants.json"


@cache
def measured() -> dict:
    """The file's contents: ``{model: {constant: value}}``."""
    return json.loads(resources.files("granular_column.cost").joinpath(FILE).read_text())


def section(model: str) -> dict:
    """The constants of one model (``linear``, ``hertz``, ``moving``, ``request``, ``studies``)."""
    return measured()[model]
