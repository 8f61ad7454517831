#!/usr/bin/env python3
"""Print the constraints file (constraints.txt): every package the project and its test and
cluster extras need, transitively, at the version installed in this environment.

Run it in the environment the committed results and files were made with:

    python .ci/freeze_constraints.py > constraints.txt
"""

from __future__ import annotations

import importlib.metadata as md
import re
import sys
import tomllib
from pathlib import Path

from packaging.markers import default_environment
from packaging.requirements import Requirement

EXTRAS = ("test", "cluster")


def _name(requirement: Requirement) -> str:
    return re.sub(r"[-_.]+", "-", requirement.name).lower()


def project_requirements(pyproject: Path) -> list[Requirement]:
    project = tomllib.loads(pyproject.read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in EXTRAS:
        reqs += project["optional-dependencies"].get(extra, [])
    return [Requirement(r) for r in reqs]


def installed_closure(roots: list[Requirement]) -> dict[str, str]:
    """name -> installed version of every requirement reachable from `roots` in this environment."""
    env = default_environment()
    found: dict[str, tuple[str, set[str]]] = {}
    stack = list(roots)
    while stack:
        req = stack.pop()
        name = _name(req)
        known_extras = found.get(name, ("", set()))[1]
        if name in found and set(req.extras) <= known_extras:
            continue
        try:
            dist = md.distribution(req.name)
        except md.PackageNotFoundError:
            sys.exit(f"freeze_constraints: {req.name} is required but not installed")
        extras = known_extras | set(req.extras)
        found[name] = (dist.version, extras)
        for text in dist.requires or []:
            dep = Requirement(text)
            if dep.marker is None or any(dep.marker.evaluate({**env, "extra": e}) for e in extras | {""}):
                stack.append(dep)
    return {name: version for name, (version, _) in found.items()}


def main() -> None:
    root = Path(__file__).resolve().parent.parent
    pins = installed_closure(project_requirements(root / "pyproject.toml"))
    print("# The versions the committed files (results, figures, library, network) were made with.")
    print(f"# Python {sys.version.split()[0]}. Refresh: python .ci/freeze_constraints.py > constraints.txt")
    for name in sorted(pins):
        print(f"{name}=={pins[name]}")


if __name__ == "__main__":
    main()
