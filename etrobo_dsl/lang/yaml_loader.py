"""Build the IR from a YAML strategy (the :class:`YNode` tree of :mod:`yaml_reader`).

Every problem becomes a diagnostic and the builder goes on with the rest, so one run
reports all of them; a part that cannot be built is left out of the IR. The keys are
those of docs/language.md, "YAML syntax".
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl import ir
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.lang.yaml_reader import STR, YNode
from etrobo_dsl.lang.yaml_values import (CALIBRATION_KEYS, MACHINE_KEYS, PARAM_KEYS, PROFILE_KEYS,
                                         RUN_KEYS, SECTION_KEYS, STATE_KEYS, TIMEOUT_KEYS, TOP_KEYS,
                                         TRANSITION_KEYS, YamlBuilder, _Entries)


class StrategyBuilder(YamlBuilder):
    """The structure of a strategy file, key by key."""

    # ------------------------------------------------------------------ the file
    def strategy(self, root: YNode | None) -> ir.Strategy | None:
        if root is None:
            self.diagnostics.append(diag("E009", "the file is empty; a strategy needs 'strategy: NAME'",
                                         ir.Span(self.path, 1, 1, 1, 1)))
            return None
        top = self.mapping(root, "the strategy", TOP_KEYS)
        if top is None:
            return None
        name_node = self.require(top, "strategy", "the strategy", root, "add 'strategy: my_strategy' at the top")
        name = self.name(name_node, "'strategy'") if name_node else None
        header = {k: self.ref(top[k][1], f"'{k}'") if k in top else None for k in ("robot", "course")}
        params = tuple(self.params(top["params"][1])) if "params" in top else ()
        calibration = self.calibration(top["calibration"][1]) if "calibration" in top else None
        profiles = tuple(self.profiles(top["profiles"][1])) if "profiles" in top else ()
        plan = tuple(self.plan(top["plan"][1])) if "plan" in top else ()
        machines = tuple(self.machines(top["machines"][1])) if "machines" in top else ()
        return ir.Strategy(name or "", header["robot"], header["course"],
                           self._opt(top, "target", "'target'"), params, calibration, profiles,
                           plan, machines, self.reqs(top), root.span(self.path))

    def params(self, node: YNode) -> Iterator[ir.Param]:
        for name, key, value in self.named_entries(node, "'params'"):
            what = f"param '{name}'"
            span = ir.Span(self.path, key.line, key.column, value.end_line, value.end_column)
            if value.kind != "map":
                default = self.expr(value, what)
                if default is not None:
                    yield ir.Param(name, default, span=span)
                continue
            e = self.mapping(value, what, PARAM_KEYS)
            if e is None:
                continue
            v = self.require(e, "value", what, key, "e.g. 'value: 15 mm'")
            default = self.expr(v, what) if v else None
            low = high = None
            if "range" in e:
                rng = e["range"][1]
                if self._shape(rng, "seq", f"the range of {what}") and len(rng.value) == 2:
                    low, high = (self.expr(n, f"the range of {what}") for n in rng.value)
                elif rng.kind == "seq":
                    self._err("E006", f"the range of {what} must be [low, high]", rng)
            doc = self.text(e["doc"][1], f"the doc of {what}") if "doc" in e else None
            if default is not None:
                yield ir.Param(name, default, low, high, doc, self.reqs(e), span)

    def calibration(self, node: YNode) -> ir.Calibration | None:
        e = self.mapping(node, "'calibration'", CALIBRATION_KEYS)
        if e is None:
            return None
        values = {}
        for k in ("black", "white", "threshold"):
            v = self.require(e, k, "'calibration'", node, "e.g. black: sample, white: sample, threshold: 50 %")
            values[k] = self.expr(v, f"calibration '{k}'") if v else None
        if any(v is None for v in values.values()):
            return None
        return ir.Calibration(values["black"], values["white"], values["threshold"],  # type: ignore[arg-type]
                              self.reqs(e), node.span(self.path))

    def profiles(self, node: YNode) -> Iterator[ir.Profile]:
        for name, key, value in self.named_entries(node, "'profiles'"):
            what = f"profile '{name}'"
            span = ir.Span(self.path, key.line, key.column, value.end_line, value.end_column)
            e: _Entries = {}
            ctrl: YNode | None = value
            if value.kind == "map":
                e = self.mapping(value, what, PROFILE_KEYS) or {}
                ctrl = self.require(e, "controller", what, key, "e.g. 'controller: pid(kp=0.8, ki=0, kd=0)'")
            call = self.call(ctrl, what, bare_name=False) if ctrl else None
            if call is not None:
                yield ir.Profile(name, call, self.reqs(e), span)

    # ------------------------------------------------------------------ the plan
    def plan(self, node: YNode) -> Iterator[ir.PlanItem]:
        if not self._shape(node, "seq", "'plan'"):
            return
        for item in node.value:
            if item.kind == "map" and any(k.value == "run" for k, _ in item.value):
                run = self.run_item(item)
                if run is not None:
                    yield run
            elif item.kind == "map" and any(k.value == "section" for k, _ in item.value):
                section = self.section(item)
                if section is not None:
                    yield section
            elif self._shape(item, "map", "a plan item"):
                self._err("E009", "a plan item needs 'section: NAME' or 'run: MACHINE'", item,
                          "e.g. '- section: first_straight' with 'do:' and 'until:'")

    def section(self, node: YNode) -> ir.Section | None:
        e = self.mapping(node, "a plan section", SECTION_KEYS)
        if e is None:
            return None
        name = self.name(e["section"][1], "the section name")
        what = f"section '{name}'"
        do_node = self.require(e, "do", what, node, "e.g. 'do: line_trace(edge=left, profile=straight)'")
        do = self.action(do_node, f"'do' of {what}") if do_node else None
        until = self._opt(e, "until", f"'until' of {what}")
        budget = self._opt(e, "budget", f"'budget' of {what}")
        goal = "goal" in e and self._flag(e["goal"][1], "goal", what)
        if name is None or do is None:
            return None
        return ir.Section(name, do, until, budget, self.reqs(e), node.span(self.path), goal=goal)

    def run_item(self, node: YNode) -> ir.RunMachine | None:
        e = self.mapping(node, "a plan 'run' item", RUN_KEYS)
        if e is None:
            return None
        machine = self.call(e["run"][1], "'run'", bare_name=True)
        label = self.name(e["as"][1], "'as'") if "as" in e else None
        budget = self._opt(e, "budget", "'budget' of the run")
        goal = "goal" in e and self._flag(e["goal"][1], "goal", "the run")
        if machine is None:
            return None
        return ir.RunMachine(machine, label, budget, self.reqs(e), node.span(self.path), goal=goal)

    # ------------------------------------------------------------------ machines
    def machines(self, node: YNode) -> Iterator[ir.Machine]:
        for name, key, value in self.named_entries(node, "'machines'"):
            what = f"machine '{name}'"
            e = self.mapping(value, what, MACHINE_KEYS)
            if e is None:
                continue
            params: list[ir.Param] = []
            if "params" in e:
                for pname, pkey, pvalue in self.named_entries(e["params"][1], f"the params of {what}"):
                    default = self.expr(pvalue, f"param '{pname}' of {what}")
                    if default is not None:
                        span = ir.Span(self.path, pkey.line, pkey.column, pvalue.end_line, pvalue.end_column)
                        params.append(ir.Param(pname, default, span=span))
            initial, initial_span = None, None
            if "initial" in e:
                initial = self.name(e["initial"][1], f"the initial state of {what}")
                initial_span = e["initial"][1].span(self.path)
            transitions = tuple(self.transitions(e["transitions"][1], what)) if "transitions" in e else ()
            states = tuple(self.states(e["states"][1], what)) if "states" in e else ()
            span = ir.Span(self.path, key.line, key.column, value.end_line, value.end_column)
            yield ir.Machine(name, initial, states, transitions, tuple(params), self.reqs(e),
                             initial_span, span)

    def states(self, node: YNode, machine: str) -> Iterator[ir.State]:
        for name, key, value in self.named_entries(node, f"the states of {machine}"):
            span = ir.Span(self.path, key.line, key.column, value.end_line, value.end_column)
            what = f"state '{name}'"
            if value.kind == "scalar" and value.tag == STR and value.value == "final":
                yield ir.State(name, final=True, span=span)
                continue
            if value.kind == "scalar":
                self._err("E006", f"{what} must be a mapping (do:, transitions: ...) or 'final', "
                          f"found {value.value!r}", value)
                continue
            e = self.mapping(value, what, STATE_KEYS)
            if e is None:
                continue
            if "final" in e and self._final(e["final"][1], what):
                extra = [k for k in e if k not in ("final", "req")]
                for k in extra:
                    self._err("E006", f"final {what} cannot have '{k}:'", e[k][0],
                              "a final state only ends the machine; move the behaviour to another state")
                yield ir.State(name, final=True, reqs=self.reqs(e), span=span)
                continue
            do = self.action(e["do"][1], f"'do' of {what}") if "do" in e else None
            entry = self.actions(e["entry"][1], f"'entry' of {what}") if "entry" in e else ()
            exit_ = self.actions(e["exit"][1], f"'exit' of {what}") if "exit" in e else ()
            transitions = tuple(self.transitions(e["transitions"][1], what)) if "transitions" in e else ()
            timeout = self.timeout(e["timeout"][1], what) if "timeout" in e else None
            yield ir.State(name, do, entry, exit_, transitions, timeout, False, self.reqs(e), span)

    def _final(self, node: YNode, what: str) -> bool:
        return self._flag(node, "final", what)

    def _flag(self, node: YNode, key: str, what: str) -> bool:
        """A ``true``/``false`` value (``final:``, ``goal:``); anything else is E006."""
        if node.kind == "scalar" and node.tag == "tag:yaml.org,2002:bool":
            return node.value.lower() in ("true", "yes", "on", "y")
        self._err("E006", f"'{key}' of {what} must be true or false", node)
        return False

    def transitions(self, node: YNode, owner: str) -> Iterator[ir.Transition]:
        if not self._shape(node, "seq", f"the transitions of {owner}"):
            return
        for number, item in enumerate(node.value, start=1):
            what = f"transition {number} of {owner}"
            e = self.mapping(item, what, TRANSITION_KEYS)
            if e is None:
                continue
            when = self.require(e, "when", what, item, "e.g. 'when: wheel_stall(for=200 ms)'")
            goto = self.require(e, "goto", what, item, "e.g. 'goto: climb'")
            event = self.expr(when, f"'when' of {what}") if when else None
            target = self.name(goto, f"'goto' of {what}") if goto else None
            guard = self._opt(e, "if", f"'if' of {what}")
            effects = self.actions(e["effect"][1], f"'effect' of {what}") if "effect" in e else ()
            if event is not None and target is not None:
                yield ir.Transition(event, target, guard, effects, self.reqs(e), item.span(self.path))

    def timeout(self, node: YNode, owner: str) -> ir.Timeout | None:
        what = f"the timeout of {owner}"
        e = self.mapping(node, what, TIMEOUT_KEYS)
        if e is None:
            return None
        after = self.require(e, "after", what, node, "e.g. 'timeout: {after: 8 s, goto: escape}'")
        goto = self.require(e, "goto", what, node)
        value = self.expr(after, f"'after' of {what}") if after else None
        target = self.name(goto, f"'goto' of {what}") if goto else None
        if value is None or target is None:
            return None
        return ir.Timeout(value, target, node.span(self.path))


def build_strategy(root: YNode | None, path: str, text: str) -> tuple[ir.Strategy | None, list]:
    """The IR of a YAML strategy and the diagnostics of building it."""
    builder = StrategyBuilder(path, text)
    strategy = builder.strategy(root)
    return strategy, builder.diagnostics
