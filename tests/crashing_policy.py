"""A spot policy for the crash test (`policy.name = "crashing_policy:factory"`, tests/ on the path):
at its first assignment it ends its process with SIGSEGV, as SUMO does when it crashes."""

from __future__ import annotations

import os
import signal


class CrashingSearch:
    name = "crashing"

    def assign(self, request, view):
        os.kill(os.getpid(), signal.SIGSEGV)


def factory(cfg, lot, rng) -> CrashingSearch:
    return CrashingSearch()
