"""A fog for a fleet: branch computation on Ray Serve replicas behind the fog gateway
(``fog serve --pool ray``). Needs the ``fleet`` extra (ray[serve])."""
