"""``etrobo-dsl courses``: list shipped courses and robot profiles."""

from __future__ import annotations

import argparse
from importlib import resources

from etrobo_dsl.robot import shipped_robots


def shipped_courses() -> list[str]:
    # the same list as etrobo_dsl.sim.shipped_courses, read here because importing
    # the simulator's course module pulls in numpy, and this command should stay light
    root = resources.files("etrobo_dsl") / "data" / "courses"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".yaml"))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    pass


def run(args: argparse.Namespace) -> int:
    print("courses: " + ", ".join(shipped_courses()))
    print("robots:  " + ", ".join(shipped_robots()))
    return 0
