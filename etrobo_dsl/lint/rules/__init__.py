"""The explicit list of lint rules, in code order (one module per rule).

The E0xx syntax codes are emitted by the loader and documented from its table
(see :mod:`etrobo_dsl.lint.rules.syntax`).
"""

from __future__ import annotations

from etrobo_dsl.lint.rules import (bad_arithmetic, bad_config, bidi_control, budget_not_time,
                                   budget_over_target,
                                   dead_end_state, done_never_fires, duplicate_name,
                                   impossible_condition,
                                   initial_state, machine_recursion, missing_argument,
                                   missing_sensor, missing_unit, no_final_state,
                                   no_path_to_final, out_of_range, over_time_limit,
                                   plan_undefined_machine, second_goal, section_without_until,
                                   shadowed_transition,
                                   unbounded_wait, uncovered_requirement, unknown_argument,
                                   unknown_course, unknown_name, unknown_override,
                                   unknown_primitive, unknown_profile, unknown_requirement,
                                   unknown_robot, unknown_state, unreachable_state,
                                   unused_definition, unused_suppression, value_before_produced,
                                   value_never_produced, wrong_dimension, wrong_drive, wrong_type)

RULE_MODULES = (
    # E1xx references
    unknown_primitive, unknown_profile, unknown_name, unknown_state, unknown_robot,
    unknown_argument, duplicate_name, missing_sensor, wrong_drive, unused_definition,
    # E2xx flow and liveness
    initial_state, no_final_state, no_path_to_final, dead_end_state, done_never_fires,
    machine_recursion, value_never_produced, unreachable_state, unbounded_wait,
    value_before_produced, impossible_condition, shadowed_transition,
    # E3xx parameters and units
    missing_argument, wrong_type, missing_unit, wrong_dimension, out_of_range,
    unknown_override, bad_arithmetic,
    # E4xx time budgets
    budget_over_target, budget_not_time, over_time_limit, second_goal,
    # E5xx course and plan
    unknown_course, section_without_until, plan_undefined_machine,
    # E6xx traceability
    unknown_requirement, uncovered_requirement,
    # E9xx meta
    unused_suppression, bad_config, bidi_control,
)
