"""The closed-loop flight simulator (docs/flight.md): the Crazyflie in pybullet with its
firmware's controllers (crazyflie), nanocockpit's follow-me filter and controller
(followme), the subject's paths (path), the predictors and their timing on the target
hardware (predictors, timing), the flight loop and its summary (flight) and its plots
(plots). Processes, frame sources and recordings come from branchguard.sim."""
