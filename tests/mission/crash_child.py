"""A mission runner that a test kills with SIGKILL at random moments.

    python crash_child.py missions.db run.log
"""

import os
import random
import sys
import time

from ambinav.mission.scheduler import Outcome, Scheduler, Status


def main(db: str, log: str) -> None:
    def write(line: str) -> None:
        with open(log, "a") as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())

    started = set()

    def executor(mission, cancel):
        started.add(mission.id)
        write(f"start {mission.id} {mission.attempts} {os.getpid()}")
        time.sleep(random.uniform(0.05, 0.25))
        return Outcome(Status.SUCCEEDED, None)

    def on_change(mission):
        # "end" is logged once the outcome is committed: that is when an attempt counts as done.
        if mission.status.terminal and mission.id in started:  # not the crash rule's failures
            write(f"end {mission.id} {mission.attempts} {os.getpid()}")

    Scheduler(db, lease=5.0).run(executor, poll=0.02, until_idle=True, on_change=on_change)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
