"""branchguard: secure split (edge-fog) inference with random-branch verification.

The float world (models, data, train) needs torch; the verified path (engine, protocol,
runtime) needs only numpy and the standard library.
"""

import os as _os

# The flight's controller (drone-controllers, flightsim/crazyflie.py) needs SciPy's array API mode,
# which can only be chosen before SciPy is first imported: choose it here, unless the user has.
_os.environ.setdefault("SCIPY_ARRAY_API", "1")

__version__ = "0.1.0"
