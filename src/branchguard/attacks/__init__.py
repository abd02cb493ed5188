"""Attacks on the edge-fog link and the fog: a protocol-aware MITM proxy, a malicious fog's
reply transforms, and experiments that measure detection against the theory."""
