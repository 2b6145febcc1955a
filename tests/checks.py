"""The pass/fail tally the CLI test scripts share (Python standard library only).

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    from checks import check, finish

check(name, cond, detail) counts one assertion and prints FAIL with the detail when it does not
hold, without stopping the script (every check of a run is reported); finish() prints the tally and
exits 1 when any failed.
"""
import sys

passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL %s %s" % (name, str(detail)[:2000]), flush=True)
    return bool(cond)


def finish(extra=""):
    print("%d passed, %d failed%s" % (passed, failed, " (%s)" % extra if extra else ""), flush=True)
    sys.exit(1 if failed else 0)


def kill_when(argv, ready, rng, max_delay, poll=0.02, timeout=600):
    """Start argv, wait until ready() holds (or the process ends, or timeout s pass), sleep a random
    delay in [0, max_delay] s drawn from rng, and SIGKILL the process if it is still running.
    Returns (killed, delay)."""
    import signal
    import subprocess
    import time
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while time.time() - t0 < timeout and p.poll() is None and not ready():
        time.sleep(poll)
    delay = rng.uniform(0.0, max_delay)
    time.sleep(delay)
    killed = p.poll() is None
    if killed:
        p.send_signal(signal.SIGKILL)
    p.communicate()
    return killed, delay
