"""Take docs/img/viewer.png and viewer_grasps.png: `foldenv view` in a headless Chromium (Debian's).

    foldenv plan --no-render --out runs/plan          # the default full fold, ~40 s
    .venv/bin/python docs/img/viewer_screenshots.py runs/plan/plan.json

viewer.png: the plan at the middle of its step STEP (default 15, a fold of the seat held by both
grippers); viewer_grasps.png: `foldenv view --task` of the default task. The browser renders
WebGL in software (SwiftShader), so each shot waits until two screenshots in a row are the same.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from PIL import Image

from foldenv.view import open_viewer

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
HERE = Path(__file__).resolve().parent


def shoot(viewer, out: Path, chromium: str, frame: int | None = None) -> None:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(tempfile.mkdtemp(), executable_path=chromium, args=ARGS,
                                                    headless=True, viewport={"width": 1280, "height": 760})
        try:
            page = ctx.new_page()
            page.goto(viewer.url, timeout=120_000)
            page.wait_for_selector("canvas", timeout=120_000)
            time.sleep(2)
            if frame is not None:
                page.get_by_role("slider").first.wait_for(timeout=120_000)
                viewer.slider.value = frame
            time.sleep(2)
            # viser's notice that WebGL runs in software is true, and not what the picture is about.
            page.evaluate("() => { for (const el of document.querySelectorAll('[role=alert]')) el.remove(); }")
            prev = None
            for _ in range(30):
                shot = page.screenshot()
                if shot == prev:
                    break
                prev = shot
                time.sleep(2)
        finally:
            ctx.close()
    tmp = out.with_suffix(".raw.png")
    tmp.write_bytes(shot)
    Image.open(tmp).convert("RGB").quantize(256).save(out, optimize=True)
    tmp.unlink()
    print(f"wrote {out}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plan", help="plan.json of the default task")
    ap.add_argument("--step", type=int, default=15, help="plan step to show (default: %(default)s)")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--out", type=Path, default=HERE)
    a = ap.parse_args()

    v = open_viewer(a.plan, port=0)
    try:
        frames = [i for i, f in enumerate(v.frames) if f.step == a.step]
        shoot(v, a.out / "viewer.png", a.chromium, frames[len(frames) // 2])
    finally:
        v.close()
    v = open_viewer(port=0)
    try:
        shoot(v, a.out / "viewer_grasps.png", a.chromium)
    finally:
        v.close()


if __name__ == "__main__":
    main()
