"""The README's replay picture, and the sizes of the pages behind it.

    python tools/replay_screenshot.py            # prints the sizes, writes the picture to a temp folder
    python tools/replay_screenshot.py --write    # ... and to docs/img/replay.png

Runs ``etrobo-dsl trials strategies/l_course.etr -n 30 --traces DIR``, then
``etrobo-dsl replay DIR/*.npz -o l.html`` and ``replay`` of the nominal run alone, and
photographs the 30-run page in headless Chromium (the system's, as the tests use it:
``$ETROBO_DSL_CHROMIUM`` or ``chromium`` on the PATH).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PICTURE = ROOT / "docs" / "img" / "replay.png"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help=f"write {PICTURE.relative_to(ROOT)}")
    args = ap.parse_args()
    from etrobo_dsl.cli.main import main as cli

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    with tempfile.TemporaryDirectory(prefix="replay-shot-") as tmp:
        runs, page, one = Path(tmp) / "runs", Path(tmp) / "l.html", Path(tmp) / "one.html"
        strategy = str(ROOT / "strategies" / "l_course.etr")
        if cli(["trials", strategy, "-n", "30", "--traces", str(runs)]) != 0:
            return 1
        traces = sorted(str(p) for p in runs.glob("*.npz"))
        if cli(["replay", *traces, "-o", str(page)]) != 0:
            return 1
        if cli(["sim", strategy, "--trace", str(Path(tmp) / "nominal.npz")]) != 0:
            return 1
        if cli(["replay", str(Path(tmp) / "nominal.npz"), "-o", str(one)]) != 0:
            return 1
        if chromium is None:
            print("no chromium on the PATH: no picture", file=sys.stderr)
            return 1
        from playwright.sync_api import sync_playwright

        out = PICTURE if args.write else Path(tempfile.gettempdir()) / "replay.png"
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
            tab = browser.new_page(viewport={"width": 1400, "height": 1150})
            tab.goto(page.resolve().as_uri())
            tab.wait_for_selector("body[data-ready='1']")
            # the failed run that got farthest before a fall or course-out, 3 s before its end
            pick = tab.evaluate("""() => { const f = replay.runs.filter((r) => r.cls === 'failed'
                && !r.status.why.startsWith('time_limit')).sort((a, b) => b.end - a.end)[0]
                || replay.runs[replay.state.run]; return [f.index, f.name, f.end]; }""")
            tab.evaluate(f"replay.select({pick[0]}); replay.seek({max(0.0, pick[2] - 3.0)})")
            print(f"shown: {pick[1]}, {max(0.0, pick[2] - 3.0):.1f} s")
            tab.screenshot(path=str(out), clip={"x": 0, "y": 0, "width": 1400, "height": 1150})
            browser.close()
        print(f"picture: {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
