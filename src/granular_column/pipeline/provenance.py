"""Which library code a workflow script runs, as a content hash.

Snakemake's code trigger sees a rule's script, not the library modules the script imports.
A rule passes ``code_hash(script)`` as a param instead: the hash covers the script and every
module of this package that it imports, directly or through other modules (found by reading
the import statements, without importing anything). Editing a kernel changes the hash of
every rule whose script reaches that kernel, and Snakemake's params trigger reruns exactly
those rules (and, through their outputs, everything downstream).

The hash is of content, so it moves only when the code does; but Snakemake records it, like
every param, in the ``.snakemake/`` of the checkout that ran the job, and also reruns a rule
whose script is newer than its outputs. A fresh clone has no such record, none of the
uncommitted intermediates (the simulated fields, the studies' per-alpha parts) and the
modification times of its checkout, so it cannot tell the committed ``results/`` from stale
ones: the README's first command regenerates everything on purpose (``--forceall``), and from
then on a change reruns exactly the rules it affects (tests/test_reruns.py). A branch switch
also reruns the rules whose script git rewrote. The stand-in that runs a script outside the
workflow (``pipeline.mock``, imported only where Snakemake has not given the script its
object) never runs in a job, and is left out.
"""

import ast
import hashlib
import os
from functools import cache
from pathlib import Path

PACKAGE = "granular_column"
PACKAGE_DIR = Path(__file__).resolve().parent.parent
OUTSIDE_JOBS = frozenset({f"{PACKAGE}.pipeline.mock"})  # modules no job runs


def module_file(name: str, package_dir: Path = PACKAGE_DIR, index: dict | None = None) -> Path | None:
    """The source file of module ``name`` of the package in ``package_dir``, or None
    (``index``: :func:`module_index` of ``package_dir``, read instead of the file system)."""
    if index is not None:
        return index.get(name)
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = Path(package_dir).joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def module_index(package_dir: Path = PACKAGE_DIR) -> dict[str, Path]:
    """{module name: its :func:`module_file`} of every module of the package in
    ``package_dir``, from one walk of the directory: a closure asks for the file of each name
    that an import statement names, thousands of times per workflow start."""
    package_dir, index = Path(package_dir), {}
    for directory, subdirs, names in os.walk(package_dir):
        subdirs[:] = sorted(d for d in subdirs if d != "__pycache__")
        parts = Path(directory).relative_to(package_dir).parts
        for file in names:
            if file.endswith(".py"):
                stem = file[:-3]
                name = ".".join([PACKAGE, *parts] if stem == "__init__" else [PACKAGE, *parts, stem])
                # module_file's order: a.py before a/__init__.py
                if stem != "__init__" or name not in index:
                    index[name] = Path(directory) / file
    return index


def _lazy_exports(init: Path) -> dict[str, str]:
    """The ``_EXPORTS`` table of a package ``__init__`` (name -> module it is loaded from)."""
    return _exports_table(init.read_text())


@cache
def _exports_table(source: str) -> dict[str, str]:
    """_lazy_exports of an ``__init__``'s text (cached by the text, as _imported_names is)."""
    for node in ast.parse(source).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "_EXPORTS" for t in node.targets):
            return ast.literal_eval(node.value)
    return {}


@cache
def _imported_names(source: str, package: str | None) -> frozenset[str]:
    """Every module and ``module.name`` that the import statements of ``source`` name
    (relative imports resolved inside ``package``); cached by the text, which a rule's hash
    reads again for every rule that imports it."""
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:  # relative import inside the package
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([module] if module else []))
            found.add(module)
            for alias in node.names:
                found.add(f"{module}.{alias.name}")
    return frozenset(found)


def imported_modules(
    path: Path, name: str | None = None, package_dir: Path = PACKAGE_DIR, index: dict | None = None
) -> set[str]:
    """Modules of this package that the file at ``path`` (module ``name``, if it is one) imports
    (``index``: :func:`module_index` of ``package_dir``).

    Importing ``a.b.c`` runs ``a`` and ``a.b`` too, so parent packages are included; a name
    taken from a package (``from a import x``) counts as module ``a.x`` when that exists.
    """
    package = None
    if name is not None:
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = {
        name
        for name in _imported_names(Path(path).read_text(), package)
        if not any(name == out or name.startswith(f"{out}.") for out in OUTSIDE_JOBS)
    }
    modules = set()
    for module in found:
        parts = module.split(".")
        for i in range(1, len(parts) + 1):
            prefix = ".".join(parts[:i])
            if module_file(prefix, package_dir, index) is not None:
                modules.add(prefix)
    for module in list(modules):
        init = module_file(module, package_dir, index)
        if init is not None and init.name == "__init__.py":
            exports = _lazy_exports(init)
            for alias in set(found) & {f"{module}.{n}" for n in exports}:
                modules.add(exports[alias.rpartition(".")[2]])
    return modules


def library_closure(script, package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """Every source file of the package in ``package_dir`` (by default this installed one)
    that running ``script`` can execute, sorted."""
    index = module_index(package_dir)
    todo = list(imported_modules(Path(script), package_dir=package_dir, index=index))
    seen = {}
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen[name] = index[name]
        todo.extend(imported_modules(seen[name], name, package_dir, index) - set(seen))
    return sorted(set(seen.values()))


def code_hash(script, package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 of ``script`` and of every module in its :func:`library_closure`."""
    package_dir = Path(package_dir)
    digest = hashlib.sha256()
    for path in [Path(script), *library_closure(script, package_dir)]:
        inside = path.is_relative_to(package_dir)
        label = path.relative_to(package_dir.parent) if inside else path.name
        digest.update(str(label).encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]
