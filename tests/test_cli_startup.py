"""The command line starts without the libraries only some commands need."""

from __future__ import annotations

import subprocess
import sys


def test_the_cli_and_a_run_without_recording_import_neither_rerun_nor_matplotlib():
    code = ("import sys, fleetpark_cosim.cli as cli, fleetpark_cosim.cosim; cli.build_parser(); "
            "print(sorted(m for m in ('rerun', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_lazy_package_names_still_resolve():
    from fleetpark_cosim import recording, report

    assert recording.RunRecorder.__name__ == "RunRecorder" and report.make_report.__name__ == "make_report"
    for package in (recording, report):  # every exported name resolves, and only those
        assert set(package.__all__) == set(package._EXPORTS)
        assert all(getattr(package, name) is not None for name in package.__all__)
    try:
        recording.no_such_name
    except AttributeError as exc:
        assert "no_such_name" in str(exc)
    else:
        raise AssertionError("an unknown name must raise AttributeError")


def test_the_cli_and_a_run_import_neither_pandas_nor_casadi_nor_numba():
    # a run writes its folder without pandas (tables.py) and places library maneuvers without CasADi
    # or numba (a build, a check or a re-plan imports them); the parser's subcommands import theirs
    # when they run
    code = ("import sys, fleetpark_cosim.cli as cli, fleetpark_cosim.run; cli.build_parser(); "
            "print(sorted(m for m in ('pandas', 'casadi', 'numba', 'xml.sax.saxutils') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
