"""Ctrl-C while stepping, and no leak over repeated runs (in subprocesses)."""

import os
import signal
import subprocess
import sys
import textwrap
import time

from conftest import LEDGE


def start(code):
    return subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(code)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def interrupt_when_ready(p, timeout=60):
    line = p.stdout.readline()
    assert line.strip() == "stepping", (line, p.stderr.read())
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=timeout)
    return out, err, time.monotonic() - t0


def test_ctrl_c_interrupts_a_long_step_promptly():
    p = start(f"""
        import scree, time
        sim = scree.Simulation(scree.Scenario.load({str(LEDGE)!r}), threads=2)
        print("stepping", flush=True)
        try:
            sim.step(10**9)
        except KeyboardInterrupt:
            print("interrupted", sim.steps, flush=True)
            n = sim.steps
            sim.step(10)  # the state stays usable
            assert sim.steps == n + 10
            print("ok", flush=True)
    """)
    out, err, dt = interrupt_when_ready(p)
    lines = out.split()
    assert p.returncode == 0, err
    assert lines[0] == "interrupted" and int(lines[1]) > 0 and lines[-1] == "ok", out
    assert dt < 5.0, dt


def test_ctrl_c_stops_a_run_with_a_checkpoint(tmp_path):
    out_dir = tmp_path / "run"
    p = start(f"""
        import scree
        s = scree.Scenario.load({str(LEDGE)!r}, set={{"run.duration": 10.0}})
        print("stepping", flush=True)
        try:
            scree.run(s, {str(out_dir)!r}, threads=2)
        except KeyboardInterrupt as e:
            print("interrupted:", e, flush=True)
    """)
    out, err, dt = interrupt_when_ready(p)
    assert p.returncode == 0, err
    assert "interrupted: stopped by SIGINT at step" in out, (out, err)
    # the facts, without the command line's advice on what to type next
    assert f"checkpoint written to {out_dir / 'checkpoints'}" in out, out
    assert "scree resume" not in out, out
    assert list((out_dir / "checkpoints").glob("checkpoint-*.bin"))
    assert dt < 5.0, dt


def test_no_leak_over_repeated_runs():
    # RSS after 20 create/step/drop cycles (with views kept over a step
    # and dropped) stays within 4 MB of that after the first 5: one
    # simulation of the ledge (state, lists, histories, detached views)
    # left behind per cycle would add more; and no threads pile up
    p = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(f"""
            import gc, scree
            def rss():
                with open("/proc/self/statm") as f:
                    return int(f.read().split()[1]) * 4096
            def threads():
                with open("/proc/self/status") as f:
                    return next(int(l.split()[1]) for l in f if l.startswith("Threads:"))
            s = scree.Scenario.load({str(LEDGE)!r})
            for k in range(25):
                sim = scree.Simulation(s, threads=2)
                x = sim.positions
                sim.step(50)
                c = sim.contacts()
                y = sim.velocities
                del sim, x, y, c
                gc.collect()
                if k == 4:
                    base, base_threads = rss(), threads()
            # a dropped pool's threads end asynchronously: give the last
            # ones a moment (a leak stays above the base however long)
            import time
            for _ in range(40):
                if threads() <= base_threads:
                    break
                time.sleep(0.05)
            print(base, rss(), base_threads, threads())
        """)],
        capture_output=True,
        text=True,
        check=True,
    )
    base, end, base_threads, end_threads = map(int, p.stdout.split())
    assert end - base < 4 * 2**20, (base, end)
    # each simulation's pool and step team end with it
    assert end_threads <= base_threads, (base_threads, end_threads)
