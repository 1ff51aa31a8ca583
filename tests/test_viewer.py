"""`foldenv view`: the viser viewer of a plan, an execution's results and a task's grasps.

The browser test drives Debian's Chromium headless with playwright (not playwright's own
browser download): it loads the page, waits for the scene's canvas, moves the timeline slider
with the keyboard and reads the drawn robot joints back from the server. It skips only where
no Chromium is installed (`apt-get install chromium`; .ci/run installs it where it can).
docs/img/viewer_screenshots.py takes the screenshots in docs/ the same way.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from dataclasses import replace
from pathlib import Path

import pytest

from foldenv.cli.common import EXIT_FAIL
from foldenv.cli.main import build_parser, main
from foldenv.model.task import load_task
from foldenv.planning import plan_task
from foldenv.planning.plan_io import write_plan
from foldenv.view import Trace, open_viewer, read_trace

CHROMIUM = next((c for c in ("/usr/bin/chromium", shutil.which("chromium") or "", shutil.which("chromium-browser") or "")
                 if c and os.access(c, os.X_OK)), None)
# --disable-gpu leaves WebGL to SwiftShader, which Chromium now enables only when asked.
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium installed (apt-get install chromium)")


@pytest.fixture(scope="module")
def short_plan(tmp_path_factory) -> Path:
    """A plan of the default chair's seat folded to 1 rad: 5 steps, planned in ~10 s."""
    task = load_task()
    names = task.scene.articulated.joint_names
    goal = tuple(1.0 if n == "seat_hinge" else v for n, v in zip(names, task.start))
    result = plan_task(replace(task, goal=goal), time_limit=120)
    assert result.solved, result.search.reason
    path = tmp_path_factory.mktemp("view") / "plan.json"
    write_plan(result, path)
    return path


@pytest.fixture
def viewer(short_plan):
    v = open_viewer(short_plan, port=0)
    yield v
    v.close()


def test_timeline_is_every_waypoint_as_the_validator_replays_it(viewer, short_plan):
    doc = json.loads(short_plan.read_text())
    assert len(viewer.frames) == sum(len(s["robot_waypoints"]) for s in doc["steps"])
    assert viewer.violation is None and "valid: replayed densely" in viewer.header.content
    grasp = next(i for i, s in enumerate(doc["steps"]) if s["kind"] == "grasp")
    frames = [f for f in viewer.frames if f.step == grasp]
    arm = doc["steps"][grasp]["arm"]
    assert arm not in frames[0].held and frames[-1].held[arm] == doc["steps"][grasp]["stance_after"][arm]
    last = len(viewer.frames) - 1
    viewer.show(last)
    assert viewer.drawn_robot_q() == pytest.approx(doc["steps"][-1]["robot_waypoints"][-1], abs=1e-9)
    assert json.loads(viewer.joints_text.value) == pytest.approx(viewer.drawn_robot_q(), abs=1e-5)
    held = doc["steps"][-1]["stance_after"]
    for a, g in held.items():
        if g:
            assert f"{a} gripper holds {g}" in viewer.stance_text.value
            assert viewer.grasp_frames.held_frames[g].visible
    assert viewer.step_text.value.startswith(f"step {len(doc['steps']) - 1} ")


def test_invalid_plan_marks_its_failing_step(short_plan, tmp_path):
    doc = json.loads(short_plan.read_text())
    doc["steps"] = doc["steps"][:3]  # stops before the fold: the goal is not reached
    cut = tmp_path / "plan.invalid.json"
    cut.write_text(json.dumps(doc))
    v = open_viewer(cut, port=0)
    try:
        assert v.violation is not None and v.violation.step == 2, v.violation
        assert v.failed_step() == 2 and "INVALID" in v.header.content
        v.show(v.first_frame(2))
        assert "FAILS here" in v.step_text.value and "goal" in v.step_text.value
    finally:
        v.close()


def test_trace_names_the_step_a_trial_left_the_plan(tmp_path, short_plan):
    cols = "trial,seed,success,replans,wall_s,cpu_s,sim_s,plan_s,final_error_deg,track_error_deg," \
           "final_error_mm,track_error_mm,max_contact_n,reason,replan_reasons"
    (tmp_path / "results.csv").write_text(
        cols + "\n0,0,1,0,1,1,1,1,0,0,0,0,0,goal reached,\n"
        "1,1,0,2,1,1,1,1,0,0,0,0,0,gave up after 2 replans: x,after step 3: seat off | after step 0: y\n")
    t = read_trace(tmp_path)
    assert (t.failed_trial, t.failed_step, t.summary) == (1, 3, "1 of 2 trials succeed")
    v = open_viewer(short_plan, trace=tmp_path, port=0, check=False)
    try:
        assert v.failed_step() == 3 and "1 of 2 trials succeed" in v.header.content
        v.show(v.first_frame(3))
        assert "FAILS here: trial 1 first left the plan after step 3" in v.step_text.value
    finally:
        v.close()
    (tmp_path / "results.csv").write_text(cols + "\n0,0,0,0,1,1,1,1,3,3,0,0,0,goal missed by 3.0 deg,\n")
    assert read_trace(tmp_path / "results.csv").failed_step == Trace.END
    (tmp_path / "other.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not foldenv execute's results.csv"):
        read_trace(tmp_path / "other.csv")
    with pytest.raises(ValueError, match="no execution results"):
        read_trace(tmp_path / "absent")


def test_task_view_colours_grasps_by_validity():
    v = open_viewer(port=0)
    try:
        assert not v.frames and len(v.grasp_frames.frames) == len(v.task.scene.grasps)
        m = re.search(r"(\d+) candidate grasps, \*\*(\d+) reachable", v.header.content)
        assert m and 0 < int(m.group(2)) < int(m.group(1)), v.header.content
        assert v.drawn_robot_q() == pytest.approx(v.task.scene.robot_model.home_q())
    finally:
        v.close()


def test_cli_refuses_a_bad_port_and_a_trace_without_its_plan(capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["view", "--port", "70000"])
    assert exc.value.code == 2
    assert "argument --port: must be a port number in [0, 65535] (0: any free port), got '70000'" in capsys.readouterr().err
    assert main(["view", "--trace", "runs/execute", "--no-browser"]) == EXIT_FAIL
    assert "foldenv view: error: --trace: give the plan that was executed too" in capsys.readouterr().err


@pytest.mark.slow
def test_cli_serves_the_page_until_interrupted(short_plan):
    """`foldenv view PLAN --port 0` prints its URL, serves the page and stops on Ctrl-C (SIGINT)."""
    # Ctrl-C as in a terminal: a job started in the background (`make test &`) inherits SIGINT
    # ignored, and Python then installs no KeyboardInterrupt for it.
    proc = subprocess.Popen([sys.executable, "-m", "foldenv.cli", "view", str(short_plan), "--port", "0",
                             "--no-check"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        url, seen = None, []
        deadline = time.monotonic() + 120
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            seen.append(line)
            if m := re.search(r"foldenv view: serving (http://127\.0\.0\.1:\d+/)", line):
                url = m.group(1)
        assert url, "".join(seen)
        with urllib.request.urlopen(url, timeout=30) as r:
            assert r.status == 200 and b"<html" in r.read().lower()
        proc.send_signal(signal.SIGINT)
        try:
            code = proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            code = None
        rest = proc.stdout.read()
        assert code == 0 and "stopped" in rest, f"exit {code}; output after the URL:\n{rest}"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


@pytest.mark.slow
@needs_chromium
def test_chromium_moves_the_slider_and_the_robot_follows(viewer, tmp_path):
    from playwright.sync_api import sync_playwright

    last = len(viewer.frames) - 1
    start_q = viewer.drawn_robot_q()
    assert viewer.index == 0
    with sync_playwright() as pw:
        browser = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True,
            viewport={"width": 800, "height": 600})
        try:
            page = browser.new_page()
            page.goto(viewer.url, timeout=60_000)
            page.wait_for_selector("canvas", timeout=60_000)
            # The GUI arrives over the websocket: the timeline slider is the scene's state.
            slider = page.get_by_role("slider").first
            slider.wait_for(timeout=60_000)
            assert page.locator("canvas").first.bounding_box()["width"] > 300
            slider.focus()
            page.keyboard.press("End")
            deadline = time.monotonic() + 30
            while viewer.index != last and time.monotonic() < deadline:
                time.sleep(0.1)
            assert viewer.index == last
            end_q = viewer.drawn_robot_q()
            assert max(abs(a - b) for a, b in zip(start_q, end_q)) > 0.1
            assert end_q == pytest.approx(viewer.frames[last].robot, abs=1e-9)
            # ... and the page shows the server's drawn joints.
            # viser's label names a wrapper, not the input: the input on the label's row.
            field = page.locator("xpath=//label[normalize-space()='robot joints']"
                                 "/ancestor::div[contains(@class, 'mantine-Flex-root')][1]//input")
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and json.loads(field.input_value() or "[]") != json.loads(viewer.joints_text.value):
                time.sleep(0.1)
            assert json.loads(field.input_value()) == pytest.approx(end_q, abs=1e-5)
            page.keyboard.press("Home")
            deadline = time.monotonic() + 30
            while viewer.index != 0 and time.monotonic() < deadline:
                time.sleep(0.1)
            assert viewer.drawn_robot_q() == pytest.approx(start_q, abs=1e-9)
        finally:
            browser.close()
