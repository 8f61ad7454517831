"""The command line starts without the libraries only some commands need."""

from __future__ import annotations

import subprocess
import sys

import pytest


def test_the_cli_and_a_run_without_recording_import_neither_rerun_nor_matplotlib():
    code = ("import sys, fleetpark_cosim.cli as cli, fleetpark_cosim.cosim; cli.build_parser(); "
            "print(sorted(m for m in ('rerun', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_lazy_package_names_still_resolve():
    from fleetpark_cosim import maneuvers, recording, report

    assert recording.RunRecorder.__name__ == "RunRecorder" and report.make_report.__name__ == "make_report"
    for package in (maneuvers, recording, report):  # every exported name resolves, and only those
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
    # or numba, nor the modules of the problem and the search (a build, a check or a re-plan imports
    # them); the parser's subcommands import theirs when they run
    absent = ("pandas", "casadi", "numba", "xml.sax.saxutils", "fleetpark_cosim.maneuvers.problem",
              "fleetpark_cosim.maneuvers.warmstart")
    code = ("import sys, fleetpark_cosim.cli as cli, fleetpark_cosim.run; cli.build_parser(); "
            f"print(sorted(m for m in {absent!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_parser_of_a_command_imports_only_the_subsystem_that_adds_it():
    code = ("import sys, fleetpark_cosim.cli as cli; cli.build_parser(sys.argv[1] or None); "
            "print(' '.join(sorted(m.split('.')[1] for m in sys.modules if m.endswith('.commands'))))")

    def loaded(command: str) -> list[str]:
        out = subprocess.run([sys.executable, "-c", code, command], capture_output=True, text=True, check=True)
        return out.stdout.split()

    everything = ["maneuvers", "recording", "report", "scenario", "sweep"]
    assert loaded("run") == [] and loaded("bench") == []
    assert loaded("sweep") == ["sweep"] and loaded("record") == ["recording"]
    assert loaded("") == everything and loaded("no-such-command") == everything


def test_help_and_every_command_still_parse(capsys):
    from fleetpark_cosim import cli

    with pytest.raises(SystemExit):
        cli.main(["--help"])
    listed = capsys.readouterr().out
    assert all(name in listed for name in (*cli.OWN_COMMANDS, *cli.SUBSYSTEM_COMMANDS))
    for command in cli.SUBSYSTEM_COMMANDS:  # each command's own parser, built alone
        with pytest.raises(SystemExit) as exit_info:
            cli.main([command, "--help"])
        assert exit_info.value.code == 0 and f"fleetpark {command}" in capsys.readouterr().out


def test_no_name_the_maneuvers_package_exports_is_shadowed_by_a_submodule():
    # importing a submodule binds its name on the package: an export of the same name would then be
    # the module, not the function, for every later `from fleetpark_cosim.maneuvers import ...`
    import importlib
    import types

    from fleetpark_cosim import maneuvers

    for module in set(maneuvers._EXPORTS.values()):
        importlib.import_module(f"fleetpark_cosim.maneuvers.{module}")
    assert [n for n in maneuvers.__all__ if isinstance(getattr(maneuvers, n), types.ModuleType)] == []
