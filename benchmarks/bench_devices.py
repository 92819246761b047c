"""Per-tick overhead of each hardware adapter's read + write, on its fake hardware.

    python benchmarks/bench_devices.py [--ticks N]

Runs the real libraries (python-ev3dev2 on the fake sysfs tree, nxt-python on the fake
brick) and times ``read()`` + ``write()`` only; the fake's own time step (consuming
writes, publishing readings) runs outside the timed part. This is the host-side cost
of the adapter and library per control period, not the link latency of a real robot
(sysfs on the EV3's ARM CPU is slower; a Bluetooth round trip to an NXT is ~30 ms).
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

from etrobo_dsl.devices.ev3dev import EV3DevDevice
from etrobo_dsl.devices.failsafe import FailSafe
from etrobo_dsl.devices.fakes.ev3_sysfs import FakeEV3Sysfs, scratch_dir
from etrobo_dsl.devices.fakes.nxt_brick import FakeNXT, FakeNXTBackend
from etrobo_dsl.devices.nxt import NXTDevice
from etrobo_dsl.robot import load_robot


def _time_ticks(device, advance, ticks: int) -> tuple[float, float]:  # noqa: ANN001
    """Mean and best-of-chunk µs per read+write tick."""
    read, write = device.read, device.write
    total, best, chunk, acc = 0.0, float("inf"), 100, 0.0
    for n in range(ticks):
        t0 = time.perf_counter()
        read()
        write(40.0, 45.0, 5.0 if n % 50 < 25 else -5.0)
        dt = time.perf_counter() - t0
        total += dt
        acc += dt
        if (n + 1) % chunk == 0:
            best, acc = min(best, acc / chunk), 0.0
        advance(device.period_s)
    return total / ticks * 1e6, best * 1e6


def bench_ev3(ticks: int, base: str | None, failsafe: bool = False) -> tuple[float, float]:
    root = Path(scratch_dir() if base is None else base) / "sys-class"
    try:
        fake = FakeEV3Sysfs(root)
        dev = EV3DevDevice(load_robot("ev3"), sysfs_root=fake.root, clock=fake.clock, sleep=fake.sleep)
        if failsafe:
            with FailSafe(dev) as safe:  # + the read watchdog (a one-shot timer per read)
                return _time_ticks(safe, fake.advance, ticks)
        return _time_ticks(dev, fake.advance, ticks)
    finally:
        shutil.rmtree(root.parent, ignore_errors=True)


def bench_nxt(ticks: int) -> tuple[float, float]:
    import nxt.locator

    fake = FakeNXT()
    backend = FakeNXTBackend(fake)
    dev = NXTDevice(load_robot("nxtrike"), connect=lambda: nxt.locator.find(backends=[backend], config=None),
                    clock=fake.clock, sleep=fake.sleep)
    # nxt-python paces I2C transactions 10 ms apart on the *host* clock (time.sleep in
    # the sonar read). On a robot the 50 ms loop never triggers it; here simulated time
    # runs far faster than the host's, so it would time the library's sleep, not its work.
    dev._s["sonar"].poll_delay = 0.0
    before = fake.telegrams
    mean, best = _time_ticks(dev, fake.advance, ticks)
    per_tick = (fake.telegrams - before) / ticks
    print(f"  nxt: {per_tick:.1f} direct-command telegrams per tick")
    return mean, best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=3000)
    args = parser.parse_args()
    print(f"per-tick read()+write(), {args.ticks} ticks, real libraries on fake hardware")
    mean, best = bench_ev3(args.ticks, None)
    print(f"  ev3dev (python-ev3dev2, fake sysfs in RAM): mean {mean:7.1f} us/tick, best {best:7.1f} us/tick")
    mean, best = bench_ev3(args.ticks, None, failsafe=True)
    print(f"  ev3dev inside FailSafe:                     mean {mean:7.1f} us/tick, best {best:7.1f} us/tick")
    mean, best = bench_nxt(args.ticks)
    print(f"  nxt    (nxt-python, fake brick):            mean {mean:7.1f} us/tick, best {best:7.1f} us/tick")


if __name__ == "__main__":
    main()
