"""Fake hardware under the real robot libraries (for tests, benchmarks and rehearsal).

The libraries run unmodified: :mod:`.ev3_sysfs` is a folder of sysfs attribute files
that python-ev3dev2 opens as if it were ``/sys/class``; :mod:`.nxt_brick` answers
nxt-python's direct-command telegrams on the socket-like object its backends use.
Each fake keeps a small simulated state, advances it on a simulated clock, and records
every motor command it receives.
"""
