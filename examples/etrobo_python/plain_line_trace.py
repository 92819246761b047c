"""A plain etrobo-python program (no etrobo-dsl import), written the way the library's
README shows: a P line trace on the left edge for a given number of seconds.

    etrobo-dsl sim-server --course oval --once &
    python examples/etrobo_python/plain_line_trace.py 20

It runs unchanged against the official simulator; against `etrobo-dsl sim-server` it
runs headless on our simulated course.
"""

import sys

from etrobo_python import ColorSensor, ETRobo, Hub, Motor

SECONDS = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
TARGET = 37  # between the hackev profile's black (5) and white (70)


def handler(hub: Hub, left: Motor, right: Motor, color: ColorSensor) -> None:
    if hub.get_time() > SECONDS:
        left.set_power(0)
        right.set_power(0)
        raise StopIteration
    error = color.get_brightness() - TARGET
    turn = int(0.8 * error)
    left.set_power(40 - turn)
    right.set_power(40 + turn)


(ETRobo(backend="simulator")
 .add_hub("hub")
 .add_device("left", device_type=Motor, port="C")
 .add_device("right", device_type=Motor, port="B")
 .add_device("color", device_type=ColorSensor, port="2")
 .add_handler(handler)
 .dispatch(interval=0.01, course="left"))
