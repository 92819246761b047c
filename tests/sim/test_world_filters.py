"""The world's cheap pre-checks never change an answer: a contact query or a sonar ray
that skips placing the train (because no car can reach) gives what placing it first
and asking pymunk gives, over a grid of poses round the R course's train track and a
stretch of the train's timetable."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("pymunk")

from etrobo_dsl.sim import Simulator  # noqa: E402


def _poses() -> list[tuple[float, float, float]]:
    out = []
    for x in range(2700, 3951, 50):  # the track spans x 3050..3550, y 450..1250
        for y in range(100, 1601, 50):
            out.append((float(x), float(y), math.radians((x * 7 + y * 13) % 360)))
    return out


def test_contacts_with_the_train_pre_check_equal_placing_the_train() -> None:
    sim = Simulator("R", seed=0)
    world = sim.world
    checked = touched = 0
    for k in range(0, 400, 7):  # 0 .. 11 s of the train's run
        t = k * 0.028
        for x, y, th in _poses():
            near = world.train_near(t, x, y)
            if near:  # as physics.step does
                world.place_train(t)
            fast = world.contacts(x, y, th, near)
            world.place_train(t)
            full = world.contacts(x, y, th)
            assert fast == full, (t, x, y, th)
            checked += 1
            touched += full[1]
    assert touched > 50  # the grid does meet the train: the check is not vacuous
    assert checked > 10_000


def test_sonar_with_the_train_timed_equals_placing_the_train_first() -> None:
    sim = Simulator("R", seed=0)
    world = sim.world
    seen_train = 0
    for k in range(0, 400, 11):
        t = k * 0.031
        for x, y, th in _poses()[::3]:
            fast = world.sonar_mm(x, y, th, 15.0, 2550.0, t)
            world.place_train(t)
            full = world.sonar_mm(x, y, th, 15.0, 2550.0)
            assert fast == full, (t, x, y, th)
            world._train_t = -1.0  # forget the placement: the next call decides again
            seen_train += fast < math.inf
    assert seen_train > 100
