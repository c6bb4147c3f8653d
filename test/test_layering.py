"""The layering rules of docs/architecture.md, checked on the source.

Every part of the package (a folder, or a top-level module) is listed in
:data:`MAY_IMPORT` with the parts it may import; a new part must be added here
(and to docs/architecture.md) before it can be used. Imports inside functions
count as much as module-level ones, except where :data:`LAZY_ONLY` allows a
third-party package only inside functions (an optional feature of that part).
No module imports itself back through others (:func:`import_cycles`): lazy and
``TYPE_CHECKING`` imports count, so a cycle cannot hide inside a function.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "wr_force_monitor"

#: ROS 2 client library and message packages (from a ROS install or the pypi-ros extra).
ROS = (
    "rclpy",
    "rcl_interfaces",
    "rosidl_runtime_py",
    "ament_index_python",
    "builtin_interfaces",
    "std_msgs",
    "sensor_msgs",
    "geometry_msgs",
    "diagnostic_msgs",
)

#: part -> the parts of wr_force_monitor it may import ("__init__" = the package's __version__).
MAY_IMPORT: dict[str, set[str]] = {
    "__init__": set(),
    "constants": set(),
    "errors": set(),
    "interface": set(),
    "progress": set(),
    "cdr": {"cdr"},
    "core": {"core", "constants", "errors"},
    "config": {"config", "core", "constants", "errors", "interface", "__init__"},
    "outputs": {"config", "core", "constants", "interface"},
    # config.files (where installed files are; standard library only): the message definitions
    "bag": {"bag", "cdr", "errors", "__init__", "config.files"},
    # the reference model never imports the estimator (core, nor config.params, which does)
    "sim": {"sim", "interface", "cdr", "bag", "constants", "errors", "__init__", "config.reader"}
    | {"config.files", "progress"},
    "live": {"live", "interface", "cdr", "bag", "config", "core", "outputs", "constants", "errors"},
    "offline": {"offline", "interface", "cdr", "bag", "config", "core", "outputs", "constants"}
    | {"errors"},
    "ros": {"ros", "live", "interface", "cdr", "bag", "config", "core", "outputs", "constants"}
    | {"errors", "dashboard"},
    # the web dashboard without ROS (its DDS subscriber and Foxglove bridge are in ros/)
    "dashboard": {"dashboard", "interface", "cdr", "bag", "config", "core", "outputs"}
    | {"constants", "errors", "__init__"},
    "evaluation": {"evaluation", "offline", "sim", "interface", "bag", "config", "core"}
    | {"outputs", "constants", "errors", "progress", "__init__"},
    # fleet tasks run on plain Dask workers: the offline estimator, no ROS graph, no node
    "fleet": {
        "fleet",
        "offline",
        "bag",
        "config",
        "core",
        "constants",
        "errors",
        "interface",
        "__init__",
    },
    "cli": {
        "cli",
        "fleet",
        "evaluation",
        "offline",
        "ros",
        "sim",
        "bag",
        "config",
        "core",
        "constants",
        "errors",
        "progress",
        "__init__",
        "dashboard",
    },
}

#: part -> third-party packages it may import anywhere (besides the standard library).
THIRD_PARTY: dict[str, set[str]] = {
    "__init__": set(),
    "constants": set(),
    "errors": set(),
    "interface": set(),
    "progress": {"tqdm"},
    "cdr": {"numpy"},
    "core": {"numpy", "scipy", "filterpy"},
    "config": {"numpy", "yaml"},
    "outputs": {"numpy"},
    "bag": {"numpy", "mcap", "yaml", "zstandard", "lz4"},
    "sim": {"numpy", "scipy", "yaml", "numba"},
    "live": {"numpy"},
    "offline": {"numpy"},
    "ros": {"numpy", "yaml", *ROS},
    "dashboard": {"numpy"},
    "evaluation": {"numpy", "scipy", "yaml", "matplotlib", "tqdm"},
    "fleet": {"numpy", "matplotlib", "dask", "distributed"},
    "cli": {"yaml", "tqdm"},
}

#: (part, package) allowed only inside functions: the feature that needs it is optional there.
LAZY_ONLY: set[tuple[str, str]] = {
    # rclpy's serializer for message objects a caller hands over (a real ROS install has it)
    ("bag", "rclpy"),
    # the dashboard's optional Foxglove WebSocket server (the `dashboard` extra)
    ("ros", "foxglove"),
}


@dataclass(frozen=True)
class Import:
    file: str  # relative to the package
    module: str
    top_level: bool
    names: tuple[str, ...] = ()  # ``from module import names``


def _part(rel: Path) -> str:
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _imports() -> dict[str, list[Import]]:
    found: dict[str, list[Import]] = {}
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG)
        tree = ast.parse(path.read_text())
        top = {id(n) for n in tree.body}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                modules = [(node.module, tuple(a.name for a in node.names))]
            elif isinstance(node, ast.Import):
                modules = [(a.name, ()) for a in node.names]
            else:
                continue
            for m, names in modules:
                imp = Import(str(rel), m, id(node) in top, names)
                found.setdefault(_part(rel), []).append(imp)
    return found


IMPORTS = _imports()
STDLIB = {
    "__future__",
    "argparse",
    "ast",
    "base64",
    "bisect",
    "collections",
    "concurrent",
    "contextlib",
    "copy",
    "csv",
    "dataclasses",
    "datetime",
    "enum",
    "functools",
    "gc",
    "glob",
    "hashlib",
    "hmac",
    "html",
    "http",
    "importlib",
    "io",
    "ipaddress",
    "itertools",
    "json",
    "math",
    "operator",
    "os",
    "pathlib",
    "pickle",
    "platform",
    "re",
    "secrets",
    "signal",
    "ssl",
    "struct",
    "sys",
    "threading",
    "time",
    "types",
    "typing",
    "urllib",
    "zlib",
}


def _internal_target(module: str) -> str:
    """``wr_force_monitor.live.monitor`` -> ``live``; ``config.reader`` kept whole (sim may use it)."""
    parts = module.split(".")
    if len(parts) == 1:
        return "__init__"
    if ".".join(parts[1:3]) in ("config.reader", "config.files"):
        return ".".join(parts[1:3])
    return parts[1]


def internal_breaches(part: str, imports: list[Import]) -> list[str]:
    allowed = MAY_IMPORT[part]
    return [
        f"{imp.file}: {imp.module}"
        for imp in imports
        if imp.module.split(".")[0] == "wr_force_monitor"
        and _internal_target(imp.module) not in allowed
        and _internal_target(imp.module).split(".")[0] not in allowed
    ]


def third_party_breaches(part: str, imports: list[Import]) -> list[str]:
    bad = []
    for imp in imports:
        root = imp.module.split(".")[0]
        if root == "wr_force_monitor" or root in STDLIB:
            continue
        if (part, root) in LAZY_ONLY:
            if imp.top_level:
                bad.append(f"{imp.file}: {imp.module} (only inside functions)")
        elif root not in THIRD_PARTY[part]:
            bad.append(f"{imp.file}: {imp.module}")
    return bad


def _module_name(file: str) -> str:
    """``sim/runner.py`` -> ``wr_force_monitor.sim.runner``; a package is its ``__init__``."""
    parts = ["wr_force_monitor", *Path(file).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def module_graph(imports: list[Import]) -> dict[str, set[str]]:
    """Module -> the package's modules it imports (``from pkg import module`` included)."""
    modules = {_module_name(imp.file) for imp in imports}
    graph: dict[str, set[str]] = {m: set() for m in modules}

    def resolve(name: str) -> str | None:
        while name and name not in modules:
            name = name.rpartition(".")[0]
        return name or None

    for imp in imports:
        if imp.module.split(".")[0] != "wr_force_monitor":
            continue
        source = _module_name(imp.file)
        for target in [f"{imp.module}.{n}" for n in imp.names] or [imp.module]:
            found = resolve(target)
            if found is not None and found != source:
                graph[source].add(found)
    return graph


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = stack[stack.index(v) :]
            del stack[stack.index(v) :]
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(cycles)


def test_every_part_is_listed() -> None:
    assert set(IMPORTS) <= set(MAY_IMPORT), "a new part: add it to MAY_IMPORT and the docs"
    assert set(MAY_IMPORT) == set(THIRD_PARTY)


@pytest.mark.parametrize("part", sorted(MAY_IMPORT))
def test_part_imports_only_what_it_may(part: str) -> None:
    bad = internal_breaches(part, IMPORTS.get(part, []))
    assert not bad, f"{part} may import only {sorted(MAY_IMPORT[part])}"


@pytest.mark.parametrize("part", sorted(THIRD_PARTY))
def test_part_needs_only_its_third_party_packages(part: str) -> None:
    bad = third_party_breaches(part, IMPORTS.get(part, []))
    assert not bad, f"{part} may import {sorted(THIRD_PARTY[part])}"


def test_ros_is_needed_only_by_ros() -> None:
    """The folder says what needs ROS: only ros/ may import rclpy and the message packages."""
    for part, packages in THIRD_PARTY.items():
        assert part == "ros" or not packages & set(ROS), part
    assert {p for p, pkg in LAZY_ONLY if pkg in ROS} <= {"bag"}


def test_node_logic_needs_neither_matplotlib_nor_numba() -> None:
    """What the onboard node loads installs without the reference model's and the report's deps."""
    onboard = ("live", "ros", "outputs", "interface", "cdr", "bag", "config", "core")
    for part in onboard:
        assert not THIRD_PARTY[part] & {"matplotlib", "numba"}, part
        assert not MAY_IMPORT[part] & {"sim", "evaluation", "cli"}, part


def test_the_checks_report_a_breach() -> None:
    """The checker itself: live importing rclpy or offline, bag importing rclpy at module level."""
    live = [
        Import("live/x.py", "rclpy.node", True),
        Import("live/x.py", "wr_force_monitor.offline.inputs", False),
        Import("live/x.py", "wr_force_monitor.core.safety", True),
    ]
    assert internal_breaches("live", live) == ["live/x.py: wr_force_monitor.offline.inputs"]
    assert third_party_breaches("live", live) == ["live/x.py: rclpy.node"]
    bag = [Import("bag/y.py", "rclpy.serialization", True)]
    assert third_party_breaches("bag", bag) == [
        "bag/y.py: rclpy.serialization (only inside functions)"
    ]
    sim = [Import("sim/z.py", "wr_force_monitor.config.params", True)]
    assert internal_breaches("sim", sim) == ["sim/z.py: wr_force_monitor.config.params"]


def test_the_dashboard_serves_without_rclpy_in_the_process() -> None:
    """The page, the recordings and the command import without ROS (ros/ has the DDS side)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import wr_force_monitor.dashboard.server, wr_force_monitor.dashboard.recording\n"
        "import wr_force_monitor.cli.dashboard\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('rclpy', 'foxglove')]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_only_the_fleet_needs_dask() -> None:
    for part, packages in THIRD_PARTY.items():
        assert part == "fleet" or not packages & {"dask", "distributed"}, part


def test_no_module_imports_itself_back() -> None:
    """No import cycle, lazy or not: integrating (sim.runner) and recording
    (sim.recording, sim.messages) used to import each other."""
    graph = module_graph([imp for found in IMPORTS.values() for imp in found])
    assert "wr_force_monitor.sim.messages" in graph["wr_force_monitor.sim.recording"]
    assert import_cycles(graph) == []


def test_the_cycle_check_finds_a_cycle() -> None:
    """The checker itself: a lazy ``from pkg import module`` closes a cycle, a chain does not."""
    imports = [
        Import("sim/runner.py", "wr_force_monitor.sim", False, ("messages",)),
        Import("sim/messages.py", "wr_force_monitor.sim.runner", True, ("SampleBlock",)),
        Import("sim/recording.py", "wr_force_monitor.sim.runner", True, ("prepare",)),
        Import("sim/recording.py", "numpy", True),
    ]
    graph = module_graph(imports)
    assert graph["wr_force_monitor.sim.runner"] == {"wr_force_monitor.sim.messages"}
    assert import_cycles(graph) == [
        ["wr_force_monitor.sim.messages", "wr_force_monitor.sim.runner"]
    ]
    assert import_cycles(module_graph(imports[1:])) == []


def environment_writes(tree: ast.AST) -> list[int]:
    """Lines that change ``os.environ`` (assignment, ``del``, a mutating method, putenv)."""

    def is_environ(node: ast.AST) -> bool:
        return isinstance(node, ast.Attribute) and node.attr == "environ"

    lines = []
    for node in ast.walk(tree):
        targets: list[ast.AST] = []
        if isinstance(node, ast.Assign | ast.AugAssign | ast.Delete):
            targets = node.targets if isinstance(node, ast.Assign | ast.Delete) else [node.target]
        if any(isinstance(t, ast.Subscript) and is_environ(t.value) for t in targets):
            lines.append(node.lineno)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            f = node.func
            mutating = {"setdefault", "update", "pop", "popitem", "clear"}
            if (is_environ(f.value) and f.attr in mutating) or f.attr in ("putenv", "unsetenv"):
                lines.append(node.lineno)
    return sorted(lines)


def test_library_code_leaves_the_environment_alone() -> None:
    """No module sets AMENT_PREFIX_PATH (or anything else): the message definitions and the
    package's files are searched in config.files.prefixes() (AMENT_PREFIX_PATH, then sys.prefix)."""
    bad = [
        f"{path.relative_to(PKG)}:{line}"
        for path in sorted(PKG.rglob("*.py"))
        for line in environment_writes(ast.parse(path.read_text()))
    ]
    assert not bad


def test_the_environment_check_finds_a_write() -> None:
    code = (
        "import os\n"
        "os.environ.setdefault('AMENT_PREFIX_PATH', '/x')\n"
        "os.environ['A'] = 'b'\n"
        "value = os.environ.get('A')\n"
        "del os.environ['A']\n"
        "os.putenv('B', 'c')\n"
    )
    assert environment_writes(ast.parse(code)) == [2, 3, 5, 6]
