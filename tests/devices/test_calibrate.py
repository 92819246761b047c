"""The calibration flow: prompt, Enter or touch button, averaging."""

from __future__ import annotations

import io

from etrobo_dsl.devices.calibrate import StreamPrompt, sample_light, wait_for_user


def test_stream_prompt_takes_a_line_from_a_pipe() -> None:
    out = io.StringIO()
    prompt = StreamPrompt(io.StringIO("\n"), out)
    prompt.show("put the sensor over BLACK")
    assert prompt.confirmed()
    assert "BLACK" in out.getvalue()
    assert prompt.confirmed()  # EOF counts as yes: a script cannot answer twice


def test_touch_press_and_release_confirms() -> None:
    states = iter([False, True, True, False, False])
    slept: list[float] = []
    wait_for_user("go", None, lambda: next(states), slept.append, 0.01)
    assert len(slept) == 3  # released on the fourth look


def test_holding_the_button_does_not_confirm_until_released() -> None:
    states = iter([True] * 10 + [False])
    slept: list[float] = []
    wait_for_user("go", None, lambda: next(states), slept.append, 0.01)
    assert len(slept) == 10


def test_sample_is_the_mean_of_a_burst() -> None:
    values = iter(range(20))
    mean = sample_light("white", read_light=lambda: float(next(values)), touch=None, prompt=None,
                        sleep=lambda s: None, period_s=0.01)
    assert mean == sum(range(20)) / 20
