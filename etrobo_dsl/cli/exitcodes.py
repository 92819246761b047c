"""Each command's exit codes: the end of its ``--help`` and the tables of docs/cli.md
(``tools/gen_cli_doc.py``) come from here. 3 (internal error) and 130 (interrupted)
are common to all."""

from __future__ import annotations

#: the codes each command uses, with what each means for that command
EXIT_CODES: dict[str, dict[int, str]] = {
    "lint": {0: "no error-level finding (warnings alone exit 0)", 1: "an error-level finding",
             2: "a path is missing or unreadable, no strategy file found, unknown --select/--ignore code"},
    "rule": {0: "the rule was printed", 2: "unknown rule, or no CODE given (the list is printed)"},
    "fmt": {0: "printed / rewritten / already formatted", 1: "--check: a file would change; or a file has errors",
            2: "a file is missing or not .etr"},
    "convert": {0: "converted", 1: "the input has syntax errors (they are printed)",
                2: "the input is missing, or -o cannot be written or is the input"},
    "schema": {0: "printed or written", 2: "-o cannot be written"},
    "graph": {0: "drawn", 1: "the strategy has syntax errors", 2: "missing file, unknown --machine, no machines"},
    "primitives": {0: "listed", 2: "no primitive of that name"},
    "sim": {0: "simulated (whether or not the run completed the course)",
            1: "the strategy (with --set) has lint errors: refused, the findings are printed",
            2: "missing file, unknown course or robot, unwritable --trace/--plot, bad option"},
    "score": {0: "simulated", 1: "a strategy has lint errors: refused",
              2: "missing file, unknown course, bad option"},
    "plot": {0: "the picture was written",
             2: "the trace is missing or not a trace, unknown --course, -o cannot be written"},
    "replay": {0: "the page was written",
               2: "a trace is missing or not a trace, -o cannot be written or does not end in .html, "
                  "the traces do not fit --max-size"},
    "diff": {0: "the runs do not part (within --threshold, the same events)", 1: "the runs differ; or, "
             "given strategies, one has lint errors", 2: "a file is missing or not a trace, a bad option"},
    "trials": {0: "the trials ran (the summary says how many succeeded; trials that raised are a warning)",
               1: "the strategy (with --set) has lint errors: no trial ran; or every trial raised: "
                  "nothing was measured",
               2: "missing file or a directory, -n < 1, bad --set/--randomize/--workers, unknown "
                  "course or robot, unwritable --out (a directory, or below a file): no trial ran"},
    "sweep": {0: "the sweep ran", 1: "a grid value or --set fails lint: no trial ran; or every "
              "trial raised: nothing was measured",
              2: "no --grid, malformed --grid, the options of trials"},
    "robustness": {0: "the report was printed (knife-edge items are flagged in it)",
                   1: "the strategy (with --set) has lint errors: no trial ran; --strict: an item "
                      "is knife-edge",
                   2: "missing file, no item to probe, an unknown --items name, bad -n/--target/"
                      "--knife-edge/--workers/--set, unknown course, unwritable --out"},
    "tune": {0: "the search ran and the best point was re-checked on held-out seeds",
             1: "the strategy (with --set) has lint errors: nothing ran",
             2: "the [tune] extra (optuna) is missing, no --param, a param without a range, "
                "a --storage study searched with other options, the options of trials"},
    "trace": {0: "the matrix was printed", 1: "--strict: a spec is uncovered or an id is unknown",
              2: "a strategy or the requirements file is missing or unreadable"},
    "run": {0: "the run ended normally", 1: "lint errors, or sensors the robot does not have: nothing moved",
            2: "the device is absent or failed, unknown robot profile, bad option"},
    "fit-robot": {0: "fitted (and -o written)",
                  2: "a trace is missing or neither a trace nor an etrobo-python run log, a run log "
                     "is damaged, too few usable rows or nothing to fit, unknown robot, "
                     "-o cannot be written, SciPy (the [fit] extra) or etrobo-python is not installed"},
    "courses": {0: "listed"},
    "help": {0: "printed", 2: "unknown topic"},
    "sim-server": {0: "the controller's run ended (--once) or Ctrl-C / SIGTERM",
                   2: "a port in use, an unknown course or robot, a profile without devices.simulator ports"},
    "lsp": {0: "the editor ended the session", 2: "the [lsp] extra (pygls, lsprotocol) is not installed"},
}


def epilog(name: str) -> str | None:
    """``Exit codes: 0 ...; 1 ...; 2 ...; 3 internal error; 130 interrupted.``"""
    codes = EXIT_CODES.get(name)
    if codes is None:
        return None
    listed = "; ".join(f"{code} {text}" for code, text in sorted(codes.items()))
    return f"Exit codes: {listed}; 3 internal error (please report it); 130 interrupted."
