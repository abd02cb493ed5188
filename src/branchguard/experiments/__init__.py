"""The experiments (the top floor, under cli only): they orchestrate models, fogs, proxies and
flights to measure something, so they may import every package below them.

- attacks.py: detection trials, the security timeline, the attack matrix (docs/security.md);
- flight.py: the control table and the in-flight attack (docs/flight.md).
"""
