"""Split planner: a latency cost model over every cut pair, N and K, and detection odds."""
