"""primer: thruster-assisted legged robots, hybrid zero dynamics and the primer reference governor.

The C++ library's models, controller, walkers and campaign with NumPy arrays in and out::

    import primer
    m = primer.five_link_biped()
    gait = primer.load_gait(primer.model_path("five_link_gait.txt"), m)
    walk = primer.FiveLinkScenario().run()
    print(walk.summary.violation_fraction)

Bad input raises ValueError, a bad file or model primer.ModelError, each with primer's message;
a control tick returns a primer.Status. docs/python.md has the whole interface.
"""
import os as _os

# The shipped models travel with the package (its models/ folder) unless the caller points
# PRIMER_MODEL_DIR elsewhere.
_models = _os.path.join(_os.path.dirname(__file__), "models")
if _os.path.isdir(_models) and not _os.environ.get("PRIMER_MODEL_DIR"):
    _os.environ["PRIMER_MODEL_DIR"] = _models

from ._primer import *  # noqa: E402,F401,F403
from ._primer import ModelError, Status  # noqa: E402,F401

__all__ = [n for n in dir() if not n.startswith("_")]
