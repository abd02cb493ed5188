"""branchguard: secure split (edge-fog) inference with random-branch verification.

The float world (models, data, train) needs torch; the verified path (engine, protocol,
runtime) needs only numpy and the standard library.
"""

__version__ = "0.1.0"
