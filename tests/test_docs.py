"""The documentation runs as written: every code block of README.md and docs/**/*.md is a test
of its own, every link and file named in them exists, and the generated tables are current.

Code-block convention (docs/README.md says the same to writers):

- ```python   runs as its own test, in a fresh namespace, in a temporary working directory
              with the session's modal cache (tests/conftest.py). Keep it to a few seconds.
- ```bash     every command is checked without running it: ``vbi ...`` is parsed by vbi's own
              argument parser (subcommand and options exist, files named exist);
              ``python -m pip install -e ".[x]"`` names extras that pyproject.toml defines;
              ``python FILE.py`` names a file that exists; ``python -m MODULE`` an importable
              module. Any other command fails the test.
- ```text / ```console / ```json / bare ```   not run (output, listings, file contents).

Files are found by globbing, so documents other sessions add are tested without editing this
file. Links to documents that other branches are still writing are listed in ``COMING``.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import shlex
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", *sorted(p for p in (ROOT / "docs").rglob("*.md") if "_build" not in p.parts)]
#: Documents linked from the map that other branches are writing (they may be absent here).
COMING = {"docs/fatigue.md", "docs/traffic-model.md", "docs/forces.md", "docs/ground.md"}
RUN = {"python"}
CHECK = {"bash", "sh", "shell"}
SHOWN = {"text", "console", "json", "csv", "toml", ""}
#: At most this many lines in the front door (issue 25: "a README that fits on a few screens").
README_LINES = 150

FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```+|~~~+)(?P<info>[^\n`]*)$")


@dataclass(frozen=True)
class Block:
    path: Path
    line: int  # 1-based line of the opening fence
    lang: str
    code: str

    @property
    def id(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def blocks(path: Path) -> list[Block]:
    """Fenced code blocks of a Markdown file, indentation (list items) removed."""
    out, lines, k = [], path.read_text().splitlines(), 0
    while k < len(lines):
        m = FENCE.match(lines[k])
        if not m:
            k += 1
            continue
        indent, fence, start = len(m["indent"]), m["fence"], k
        body = []
        k += 1
        while k < len(lines) and not (lines[k].strip().startswith(fence) and lines[k].strip().strip(fence[0]) == ""):
            body.append(lines[k][indent:] if lines[k][:indent].strip() == "" else lines[k])
            k += 1
        lang = (m["info"].strip().split() or [""])[0].lower()
        out.append(Block(path, start + 1, lang, "\n".join(body) + "\n"))
        k += 1
    return out


ALL_BLOCKS = [b for doc in DOCUMENTS for b in blocks(doc)]
PYTHON = [b for b in ALL_BLOCKS if b.lang in RUN]
SHELL = [b for b in ALL_BLOCKS if b.lang in CHECK]


def test_the_documents_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in DOCUMENTS}
    assert {"README.md", "docs/verification.md", "docs/design.md"} <= names
    assert any(n.startswith("docs/guide/") for n in names)
    assert len(PYTHON) >= 8, "the guide lost its examples"


def test_the_readme_fits_on_a_few_screens():
    n = len((ROOT / "README.md").read_text().splitlines())
    assert n <= README_LINES, f"README.md has {n} lines; move detail to docs/ (limit {README_LINES})"


def test_every_block_has_a_known_language():
    unknown = [f"{b.id} ```{b.lang}" for b in ALL_BLOCKS if b.lang not in RUN | CHECK | SHOWN]
    assert not unknown, f"blocks neither run, checked nor marked as output (use ```text): {unknown}"


@pytest.mark.parametrize("block", PYTHON, ids=[b.id for b in PYTHON])
def test_python_block_runs(block: Block):
    namespace = {"__name__": "__doc_block__"}
    exec(compile(block.code, f"{block.id}", "exec"), namespace)


# ---------------------------------------------------------------------------- shell blocks


def _extras() -> set[str]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    return set(project.get("optional-dependencies", {}))


def _commands(code: str) -> list[list[str]]:
    """Shell commands of a block: comments dropped, continuation lines joined, ``&&`` split."""
    text = re.sub(r"\\\n", " ", code)
    out = []
    for line in text.splitlines():
        line = line.split(" #", 1)[0].strip()
        if not line or line.startswith("#"):
            continue
        for part in line.split("&&"):
            out.append(shlex.split(part))
    return out


def check_command(words: list[str]) -> None:
    """Raise AssertionError if ``words`` is not a command the documents may show."""
    if words[:1] == ["vbi"] or words[:3] == ["python", "-m", "scenarios.cli"]:
        from scenarios.cli import build_parser

        args = words[1:] if words[0] == "vbi" else words[3:]
        args = [a for a in args if a != "--debug"]
        try:
            build_parser().parse_args(args)
        except SystemExit as exc:
            raise AssertionError(f"vbi does not accept: {shlex.join(words)}") from exc
        for a in args:
            if a.endswith(".py"):
                assert (ROOT / a).exists(), f"{shlex.join(words)}: no file {a}"
        _check_speeds(words, args)
    elif words[:4] == ["python", "-m", "pip", "install"]:
        for w in words[4:]:
            m = re.fullmatch(r"\.\[([\w,-]+)\]", w)
            for extra in m[1].split(",") if m else []:
                assert extra in _extras(), f"{shlex.join(words)}: pyproject.toml has no extra {extra!r}"
    elif words[:3] == ["python", "-m", "pytest"]:
        pass
    elif words[:2] == ["python", "-m"]:
        assert importlib.util.find_spec(words[2]) is not None, f"no module {words[2]}"
    elif words[:1] == ["python"] and len(words) > 1 and words[1].endswith(".py"):
        assert (ROOT / words[1]).exists(), f"no file {words[1]}"
    elif words[:1] == ["du"] or words[:1] == ["git"]:
        pass
    else:
        raise AssertionError(f"unknown command in a ```bash block: {shlex.join(words)} (show output as ```text)")


def _check_speeds(words: list[str], args: list[str]) -> None:
    """A speed the command would refuse after parsing (a bare ``--speed 60`` or ``--set
    speed=20``: vbi asks for the unit) fails here, as it fails the reader who copies it."""
    from scenarios.cli.common import parse_speed

    for k, a in enumerate(args):
        given = args[k + 1] if a == "--speed" and k + 1 < len(args) else None
        if a == "--set" and k + 1 < len(args) and args[k + 1].startswith("speed="):
            given = args[k + 1].split("=", 1)[1]
        if given is not None:
            try:
                parse_speed(given, a)
            except ValueError as exc:
                raise AssertionError(f"{shlex.join(words)}: {exc}") from exc


@pytest.mark.parametrize("block", SHELL, ids=[b.id for b in SHELL])
def test_shell_block_is_a_valid_command(block: Block):
    commands = _commands(block.code)
    assert commands, f"{block.id}: empty shell block"
    for words in commands:
        check_command(words)


def test_the_command_checker_refuses_what_does_not_exist():
    bare_speeds = (["vbi", "paper", "--speed", "60"], ["vbi", "run", "examples/paper_crossing.py", "--set", "speed=20"])
    for bad in (["vbi", "papers"], ["vbi", "paper", "--sample", "3"], ["vbi", "run", "examples/none.py"], *bare_speeds):
        with pytest.raises(AssertionError):
            check_command(bad)
    with pytest.raises(AssertionError):
        check_command(["python", "-m", "pip", "install", "-e", ".[nonsense]"])
    with pytest.raises(AssertionError):
        check_command(["rm", "-rf", "x"])
    check_command(["vbi", "paper", "--out", "x", "--no-results"])
    check_command(["python", "-m", "pip", "install", "-e", ".[test]"])


def test_ci_runs_the_readme_test_command():
    """.ci/run runs the README's test command verbatim."""
    readme = [b for b in SHELL if b.path.name == "README.md"]
    ci = (ROOT / ".ci" / "run").read_text()
    test_command = next(b.code.strip() for b in readme if "pytest" in b.code)
    assert test_command in ci, f".ci/run does not run the README's test command {test_command!r}"


# -------------------------------------------------------------------------- links and paths

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
#: Repository paths named in backticks: `tests/test_road.py`, `docs/paper/study.json`.
PATH = re.compile(r"`((?:bridge_ffrf|vehicles|postproc|scenarios|tests|docs|examples|benchmarks|\.ci)/[\w./-]+)`")


def _prose(path: Path) -> str:
    """The text outside code blocks."""
    return re.sub(r"^([ \t]*)```.*?^\1```", "", path.read_text(), flags=re.S | re.M)


@pytest.mark.parametrize("doc", DOCUMENTS, ids=[d.relative_to(ROOT).as_posix() for d in DOCUMENTS])
def test_links_and_named_files_exist(doc: Path):
    text = _prose(doc)
    missing = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = (doc.parent / target.split("#")[0]).resolve()
        rel = path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)
        if not path.exists() and rel not in COMING:
            missing.append(target)
    for named in PATH.findall(text):
        name = named.split("::")[0].rstrip(".")
        if not (ROOT / name).exists() and name not in COMING and not name.startswith("docs/api/_build"):
            missing.append(named)
    assert not missing, f"{doc.relative_to(ROOT)} names files that do not exist: {missing}"


TEST_REF = re.compile(r"`?(tests/test_\w+\.py)::(\w+)`?")


def test_named_tests_exist():
    """Every ``tests/test_x.py::test_y`` a document names is a test function of that file."""
    missing = []
    for doc in DOCUMENTS:
        for file, name in TEST_REF.findall(doc.read_text()):
            path = ROOT / file
            tree = ast.parse(path.read_text()) if path.exists() else ast.Module(body=[], type_ignores=[])
            functions = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
            if name not in functions:
                missing.append(f"{doc.relative_to(ROOT)}: {file}::{name}")
    assert not missing, missing


# ---------------------------------------------------------------------------- generated parts


def _generator():
    spec = importlib.util.spec_from_file_location("docs_generate", ROOT / "docs" / "generate.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("docs_generate", module)
    spec.loader.exec_module(module)
    return module


def test_generated_tables_are_current():
    """Tables between ``<!-- generated: NAME -->`` markers equal what docs/generate.py makes
    from the committed results (regenerate: ``python docs/generate.py``)."""
    gen = _generator()
    stale = gen.stale(ROOT)
    assert not stale, f"generated parts out of date (run python docs/generate.py): {stale}"
    assert gen.used(ROOT) == set(gen.GENERATORS), "a generator is used by no document"


# ---------------------------------------------------------------------------- the design page

PACKAGES = ("bridge_ffrf", "vehicles", "postproc", "scenarios")


def _drawing() -> dict[str, set[str]]:
    """The layer drawing of docs/design.md: top-level package -> the sub-packages it names
    (``name/`` at the start of an indented line under the package's own line)."""
    text = (ROOT / "docs" / "design.md").read_text()
    block = next(b.code for b in blocks(ROOT / "docs" / "design.md") if b.lang == "text" and "bridge_ffrf/" in b.code)
    assert block in text
    named: dict[str, set[str]] = {}
    top = None
    for line in block.splitlines():
        if m := re.match(r"^(\w+)/", line):
            top = m[1]
            named.setdefault(top, set())
        elif (m := re.match(r"^\s+(\w+)/", line)) and top is not None:
            named[top].add(m[1])
    return named


def test_the_design_page_names_every_sub_package():
    """Every package and sub-package (a folder with an ``__init__.py``) is in the layer drawing of
    docs/design.md, found from the source tree, so a new one fails here until it is named."""
    named = _drawing()
    missing = [top for top in PACKAGES if top not in named]
    for top in PACKAGES:
        subs = sorted(p.parent.name for p in (ROOT / top).glob("*/__init__.py"))
        missing += [f"{top}/{s}" for s in subs if s not in named.get(top, set())]
    assert not missing, f"docs/design.md's layer drawing does not name: {missing}"
    assert "driveby" in named["scenarios"] and "fe" in named["bridge_ffrf"]  # the reader itself works


def test_the_paper_sizes_are_a_measurement_of_the_committed_study():
    """``docs/paper/sizes.json`` (``python benchmarks/paper_sizes.py``, quoted through the
    ``paper-sizes`` generator) agrees with what is committed beside it: the report embeds every
    committed figure in base64 (4 bytes per 3) plus its tables, and the output holds the report and
    one result per case. Figures that grew or shrank without a new measurement fail here."""
    import json

    from scenarios.paper import CASES

    record = json.loads((ROOT / "docs" / "paper" / "sizes.json").read_text())
    assert (record["kind"], record["version"], record["command"]) == (
        "vbi-paper-sizes", 1, "python benchmarks/paper_sizes.py",
    )  # fmt: skip
    embedded = 4 / 3 * sum(p.stat().st_size for p in (ROOT / "docs" / "paper").glob("fig*.png"))
    # tables, captions, contents and the page around them: 16 kB measured, 100 kB allowed
    assert embedded <= record["report_bytes"] <= embedded + 100_000
    assert record["results_files"] == len(CASES) and record["cache_files"] == 4  # one bridge per variant
    assert record["output_bytes"] >= record["results_bytes"] + record["report_bytes"]
