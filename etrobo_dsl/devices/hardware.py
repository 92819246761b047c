"""What the hardware adapters (ev3dev, nxt) share: configuration, pacing, calibration.

Both read their section of the robot profile, steer with the profile's steering rule,
pace the loop on a :class:`~etrobo_dsl.devices.realtime.LoopTimer` and restart that
timer once the user has finished the calibration prompts, so a run's clock and its
schedule begin when the run does, not when the adapter was opened.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from etrobo_dsl.devices.calibrate import CalibrationPrompt, sample_light
from etrobo_dsl.devices.config import DeviceConfig, device_config
from etrobo_dsl.devices.port import Surface
from etrobo_dsl.devices.realtime import Clock, LoopTimer, Sleep
from etrobo_dsl.devices.steering import SteeringRule
from etrobo_dsl.robot import RobotProfile


class PacedAdapter:
    """Base of the hardware adapters: the parts of the Device port that are the same.

    A subclass sets ``backend`` and calls :meth:`_init_pacing` from its constructor;
    it gives ``read``, ``write``, ``stop_all``, ``calibration_sample`` (through
    :meth:`_calibrate`) and ``close``.
    """

    backend = ""
    profile: RobotProfile
    config: DeviceConfig
    period_s: float
    steering: SteeringRule
    clock: Clock
    timer: LoopTimer
    prompt: CalibrationPrompt | None

    def _init_pacing(self, profile: RobotProfile, default_ports: dict[str, str], *,
                     clock: Clock | None, sleep: Sleep | None, prompt: CalibrationPrompt | None,
                     period_s: float | None) -> None:
        """Read the profile's ``devices.<backend>`` section and set up the loop timer
        (not started: the subclass starts it once the hardware is open)."""
        self.profile = profile
        self.config = device_config(profile, self.backend, default_ports)
        self.period_s = period_s or self.config.period_s
        self.steering = SteeringRule.from_profile(self.config.steering, profile.limits.get("steer_limit_deg"))
        self.clock = clock or time.monotonic
        self.timer = LoopTimer(self.period_s, self.clock, sleep or time.sleep)
        self.prompt = prompt

    def sync(self) -> bool:
        self.timer.wait()
        return True

    def timing(self) -> dict[str, float | int]:
        return self.timer.timing()

    def _calibrate(self, surface: Surface, read_light: Callable[[], float],
                   touch: Callable[[], bool] | None) -> float:
        """``calibration_sample`` on the adapter's own light and touch readers."""
        value = sample_light(
            surface,
            read_light=read_light,
            touch=touch,
            prompt=self.prompt,
            sleep=self.timer.sleep,
            period_s=self.period_s,
        )
        self.timer.start()  # the run's clock and schedule begin after the user is done
        return value


def motor_power(pct: float) -> int:
    """% power as the whole number both motor libraries take, clamped to -100..100."""
    return int(round(max(-100.0, min(100.0, pct))))
