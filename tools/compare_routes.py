"""Do two copies of the project plan the same area-II routes? (a planner change must not
change one)

    python tools/compare_routes.py ROOT_A ROOT_B

Runs the planner's search (``route._search``, not its per-process cache) in each copy,
in its own process, for all 256 layouts of the 4 x 4 grid with three bodies, boards and
room settings, and compares the routes' reprs (every leg's floats in full). Prints the
count and one SHA-256 per copy; exit 0 when they are equal, 1 when not.
"""

from __future__ import annotations

import subprocess
import sys

CHILD = """
import hashlib, itertools, sys
sys.path.insert(0, sys.argv[1])
from etrobo_dsl.mechanisms.running import route
assert route.__file__.startswith(sys.argv[1]), route.__file__
board = route.Board(300.0, 150.0, 170.0, 150.0)
calls = (("right", 250.0, 520.0, board, 65.0, 400.0, 0.0), ("left", 250.0, 520.0, None, 65.0, 0.0, 0.0),
         ("right", 180.0, 390.0, None, 200.0, 300.0, 300.0))
out = [repr(route._search(lay, *c)) for lay in itertools.product(range(4), repeat=4) for c in calls]
print(len(out), hashlib.sha256("\\n".join(out).encode()).hexdigest())
"""


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: python tools/compare_routes.py ROOT_A ROOT_B", file=sys.stderr)
        return 2
    found = []
    for root in argv:
        out = subprocess.run([sys.executable, "-c", CHILD, root], capture_output=True, text=True,
                             timeout=1200, env={"PYTHONHASHSEED": "0", "PATH": ""})
        if out.returncode != 0:
            print(f"compare_routes: {root}: {out.stderr.strip()[-500:]}", file=sys.stderr)
            return 2
        found.append(out.stdout.strip())
        print(f"{root}: {found[-1]}")
    same = found[0] == found[1]
    print("same routes" if same else "DIFFERENT routes")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
