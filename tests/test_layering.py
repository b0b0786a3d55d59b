"""The import arrows of DESIGN.md's table of parts, read from the source (no import runs).

Every `import` and `from ... import` in src/colada counts, those inside functions too (a lazy
import is still a dependency). A part may import the parts its "knows about" column names and,
through them, what those know (skills knows train, train knows data, so skills may read data);
`agents` knows every part above it, `cli.py` and `commands/` know everything. `hardware` names
only vendor SDKs, but it sits behind the envs/teleop protocols and its robot check drives the
agents' safety monitor: for it the table's row order is the rule (only parts above it).
`colada/__init__.py`, `errors.py`, `io.py`, `protocols.py` and `stats.py` are shared by every part and import no part.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
ROOT = SRC / "colada"

# DESIGN.md's table, top to bottom, and its "knows about" column (parts of colada only).
ORDER = (
    "policies",
    "data",
    "train",
    "skills",
    "envs",
    "teleop",
    "dialog",
    "speech",
    "agents",
    "bench",
    "study",
    "hardware",
    "commands",
)
KNOWS: dict[str, set[str]] = {
    "policies": set(),
    "data": set(),
    "train": {"policies", "data"},
    "skills": {"policies", "train"},
    "envs": {"data"},
    "teleop": {"envs"},
    "dialog": {"skills"},
    "speech": set(),
    "agents": set(ORDER[: ORDER.index("agents")]),
    "bench": {"skills", "envs"},
    "study": set(),
    "hardware": set(ORDER[: ORDER.index("hardware")]),
    "commands": set(ORDER[: ORDER.index("commands")]),
}
SHARED = {"colada", "colada.errors", "colada.io", "colada.protocols", "colada.stats"}

# Imports that break the arrows today, each with the issue item that removes it. The test fails
# when one of them is gone, so this list always says what remains.
KNOWN: dict[tuple[str, str], str] = {}
# Import circles are allowed only inside these folders (the FR3 and dialog issues rework them).
CIRCLES_ALLOWED = ("colada.envs.kitchen", "colada.dialog")


def _closure(part: str) -> set[str]:
    seen: set[str] = set()
    todo = list(KNOWS[part])
    while todo:
        p = todo.pop()
        if p not in seen:
            seen.add(p)
            todo += KNOWS[p]
    return seen


def _modules() -> dict[str, Path]:
    out = {}
    for f in sorted(ROOT.rglob("*.py")):
        parts = f.relative_to(SRC).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


MODULES = _modules()


def _part(module: str) -> str | None:
    """The part a module belongs to; None for the shared top-level modules."""
    if module in SHARED:
        return None
    name = module.split(".")[1]
    return "commands" if name == "cli" else name


def _resolve(name: str) -> str | None:
    """The colada module an imported name lives in (its longest known prefix)."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def _imports(module: str) -> list[tuple[int, str]]:
    """(line, colada module) for every import in `module`, nested ones included. `from pkg
    import sub` counts as an import of the submodule `pkg.sub` when there is one."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join([*up, *([node.module] if node.module else [])])
            names = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names
            ]
        else:
            continue
        for name in names:
            target = _resolve(name) if name.split(".")[0] == "colada" else None
            if target is not None and target != module:
                found.append((node.lineno, target))
    return found


IMPORTS = {m: _imports(m) for m in MODULES}


def _where(module: str) -> str:
    return MODULES[module].relative_to(ROOT).as_posix()


def test_the_table_names_every_part() -> None:
    folders = {p.name for p in ROOT.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == set(ORDER), (
        "a part folder that DESIGN.md's table does not list, or the reverse"
    )


def test_no_part_imports_one_it_does_not_know() -> None:
    bad, seen_known = [], set()
    for module, imports in IMPORTS.items():
        part = _part(module)
        for line, target in imports:
            other = _part(target)
            if part is None:
                if target not in SHARED:
                    bad.append(
                        f"{_where(module)}:{line} imports {target} (shared modules import no part)"
                    )
                continue
            if other is None or other == part or other in _closure(part):
                continue
            key = (_where(module), target)
            if key in KNOWN:
                seen_known.add(key)
                continue
            bad.append(f"{_where(module)}:{line} imports {target} ({part} does not know {other})")
    assert not bad, "imports against DESIGN.md's arrows:\n" + "\n".join(bad)
    stale = sorted(set(KNOWN) - seen_known)
    assert not stale, f"known exceptions that are fixed now; remove them from KNOWN: {stale}"


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one node (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def test_no_import_circles_between_parts() -> None:
    graph: dict[str, set[str]] = defaultdict(set)
    for module, imports in IMPORTS.items():
        for _line, target in imports:
            if (_where(module), target) in KNOWN:
                continue
            a, b = _part(module), _part(target)
            if a and b and a != b:
                graph[a].add(b)
    assert not _cycles(graph), f"parts that import each other: {_cycles(graph)}"


def test_no_import_circles_between_modules() -> None:
    def kept(m: str) -> bool:
        return not any(m == p or m.startswith(p + ".") for p in CIRCLES_ALLOWED)

    graph = {m: {t for _l, t in IMPORTS[m] if kept(t)} for m in MODULES if kept(m)}
    assert not _cycles(graph), f"modules that import each other: {_cycles(graph)}"


def test_commands_share_only_their_argument_helpers() -> None:
    # A command that needs another's logic needs it moved into a part; argument helpers shared
    # by several commands live in commands/_common.py.
    bad = [
        f"{_where(m)}:{line} imports {t}"
        for m, imports in IMPORTS.items()
        if m.startswith("colada.commands.")
        for line, t in imports
        if t.startswith("colada.commands.") and t not in (m, "colada.commands._common")
    ]
    assert not bad, "commands importing commands:\n" + "\n".join(bad)
