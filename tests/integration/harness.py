"""What the integration tests share: counting checks, stopping a process they started."""
import argparse
import signal
import subprocess


class Checker:
    """Counts passed and failed checks, printing each failure."""

    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL: " + what)


def stop(proc, timeout_s=20):
    """SIGTERM, then SIGKILL after timeout_s; returns the exit status."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        return proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


def arguments(default_domains):
    """The command line every multi-process test takes: --bin, --source, --domains A B."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="directory of the executables")
    ap.add_argument("--source", required=True, help="the source tree (configs, scenarios, scripts)")
    ap.add_argument("--domains", type=int, nargs=2, default=default_domains, help="DDS domains A and B")
    return ap.parse_args()
