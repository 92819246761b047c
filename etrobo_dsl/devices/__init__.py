"""Device access layer: the small device port and its adapters (sim, ev3dev, nxt)."""
