"""``--follow``: a live producer (a subprocess writing rows with pauses) gets each row's result
before it writes the next; Ctrl-C ends fdd with exit 130 and nothing half-written."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from interrupt import FDD, sigint_state, with_terminal_sigint

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
ENV = {**os.environ, "PYTHONPATH": str(REPO)}

# writes its header, then one row each time it is told "next" on its stdin (the pause is the wait)
PRODUCER = textwrap.dedent("""
    import sys
    sys.stdout.write(sys.argv[1] + "\\n"); sys.stdout.flush()
    for k, line in enumerate(sys.stdin):
        if line.strip() != "next":
            break
        sys.stdout.write(sys.argv[2].format(k=k, x=(k % 5) / 5) + "\\n"); sys.stdout.flush()
""")


class _Lines:
    """fdd's stdout read by a thread, so that a missing line fails the test instead of hanging it."""

    def __init__(self, stream):
        import queue
        import threading

        self.q = queue.Queue()
        self.stream = stream
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.stream:
            self.q.put(line)
        self.q.put(None)

    def readline(self, timeout=60):
        return self.q.get(timeout=timeout)

    def rest(self, timeout=60):
        out = []
        while (line := self.q.get(timeout=timeout)) is not None:
            out.append(line)
        return "".join(out)


def _pipeline(fdd_args, header, row, out=None):
    producer = subprocess.Popen([sys.executable, "-c", PRODUCER, header, row], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, text=True)
    fdd = subprocess.Popen([*FDD, "-q", *fdd_args, "-", "--follow",
                            *(["-o", str(out)] if out else [])],
                           stdin=producer.stdout, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
                           cwd=REPO)
    producer.stdout.close()
    return producer, fdd


def _next(producer):
    producer.stdin.write("next\n")
    producer.stdin.flush()


@pytest.mark.parametrize("command,header,row", [
    (["eval", "--rules", str(SPECS / "motor_winding.yaml"), "--kind", "fdeds"],
     "speed_residual,current_residual,zero_winding,winding", "{x},0.1,1,0"),
    (["diagnose", "--rules", str(SPECS / "motor_bearing.yaml"), "--exit-zero"],
     "time,speed_residual,current_residual", "{k},{x},0.3"),
    (["observability"], "time,G,P", "{k},{x},0.5"),
])
def test_each_row_is_answered_before_the_next_arrives_and_ctrl_c_exits_130(command, header, row):
    # the same command on two rows first: on a fresh clone numba compiles its kernels into the cache
    # (a minute or more on a loaded machine), which is not what the per-row waits below measure
    rows = "".join(row.format(k=k, x=0.2) + "\n" for k in range(2))
    subprocess.run([sys.executable, "-m", "fddcli", "-q", *command, "-"], input=header + "\n" + rows, text=True,
                   capture_output=True, env=ENV, cwd=REPO, timeout=900)
    producer, fdd = _pipeline(command, header, row)
    out = _Lines(fdd.stdout)
    try:
        _next(producer)
        if command[0] == "diagnose":
            _next(producer)  # the first row's step is the second row's time minus its own
        first = out.readline()               # the output header
        lines = [out.readline()]             # the first row's result, while the input is still open
        if command[0] == "diagnose":
            lines.append(out.readline())
        for _ in range(4):
            _next(producer)
            lines.append(out.readline())     # each row answered before the producer writes the next
        assert first.count(",") == lines[0].count(",") and all(ln.endswith("\n") for ln in lines)
        if command[0] == "diagnose":
            assert [ln.split(",")[0] for ln in lines] == ["0", "1", "2", "3", "4", "5"]
        state = sigint_state(fdd.pid)
        fdd.send_signal(signal.SIGINT)
        try:
            fdd.wait(timeout=60)
        except subprocess.TimeoutExpired:
            pytest.fail(f"fdd did not end within 60 s of its Ctrl-C; its signals then: {state}")
        rest = out.rest()
        err = fdd.stderr.read()
        assert fdd.returncode == 130, err
        assert "Traceback" not in err
        assert rest == "" or rest.endswith("\n")
    finally:
        producer.kill()
        fdd.kill()
        producer.wait()


def test_ctrl_c_leaves_no_output_file_half_written(tmp_path):
    out = tmp_path / "fo.csv"
    producer, fdd = _pipeline(["observability"], "time,G,P", "{k},{x},0.5", out)
    try:
        for _ in range(3):
            _next(producer)
        # wait until fdd has read and written something: the temporary sibling exists
        for _ in range(600):
            tmp = [p for p in tmp_path.iterdir() if p.name.startswith(".fo.csv.")]
            if tmp and tmp[0].stat().st_size > 0:
                break
            fdd.wait(timeout=0.05) if fdd.poll() is not None else None
            import time
            time.sleep(0.05)
        fdd.send_signal(signal.SIGINT)
        _, err = fdd.communicate(timeout=60)
        assert fdd.returncode == 130, err
        assert list(tmp_path.iterdir()) == []     # no target, no temporary, no sidecar
    finally:
        producer.kill()
        fdd.kill()
        producer.wait()


def test_follow_result_equals_the_batch_result(tmp_path, cli):
    rows = "\n".join(f"{k},{(k % 5) / 5},0.5" for k in range(20))
    data = f"time,G,P\n{rows}\n"
    assert cli("observability", "-", "--follow", stdin=data).out == cli("observability", "-", stdin=data).out


# a live read of a pipe that sends its header and one row, then nothing; a thread other than the main
# one takes the Ctrl-C (as a thread of polars, numba or BLAS may), 0.5 s into the wait
_CTRL_C_ON_A_THREAD = textwrap.dedent("""
    import os, signal, sys, threading, time
    from fddcli.data.read import iter_table_chunks

    r, w = os.pipe()
    os.write(w, b"a,b\\n1,2\\n")
    os.dup2(r, 0)
    sys.stdin = open(0, "r", closefd=False)

    def interrupt():
        time.sleep(0.5)
        signal.pthread_kill(threading.get_ident(), signal.SIGINT)
    threading.Thread(target=interrupt).start()
    start = time.monotonic()
    try:
        for table in iter_table_chunks("-", follow=True):
            print("rows", table.data.shape[0], flush=True)
    except KeyboardInterrupt:
        print(f"interrupted after {time.monotonic() - start:.1f} s")
""")


def test_a_ctrl_c_taken_by_another_thread_ends_a_live_wait():
    run = subprocess.run([sys.executable, "-c", with_terminal_sigint(_CTRL_C_ON_A_THREAD)], capture_output=True,
                         text=True, env=ENV,
                         cwd=REPO, timeout=60)
    assert run.stderr == ""
    rows, stop = run.stdout.splitlines()
    assert rows == "rows 1"
    assert stop.startswith("interrupted after ") and float(stop.split()[2]) < 5.0
