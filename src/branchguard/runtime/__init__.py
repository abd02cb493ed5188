"""Edge and fog runtimes: sockets, timers and tasks around the sans-IO protocol and the engine."""
