"""Device access layer: the small device port and its adapters.

- :mod:`.port` — the :class:`Device` port the runtime drives (the simulator implements it too);
- :mod:`.ev3dev` — EV3 under ev3dev through python-ev3dev2; :mod:`.nxt` — NXT through nxt-python;
- :mod:`.hardware` — :class:`PacedAdapter`, what those two adapters share (pacing, calibration);
- :mod:`.failsafe` — :class:`FailSafe`: every way out of a run stops the motors;
- :mod:`.realtime` — fixed-period pacing and overrun accounting for real robots;
- :mod:`.fakes` — fake hardware under the real libraries (tests, benchmarks, rehearsal).

Hardware libraries are imported only when an adapter is created.
"""
