"""Every dockbench command block of README.md and docs/*.md runs as printed
(issue 34: no documented command may break unnoticed). A block is a run of
lines indented by four spaces whose first starts with `dockbench `; the
commands of one page run in order, in one scratch folder that holds the
repository's fixtures/ and, when DOCKBENCH_SHARED_DATA is set, ../shared/data
as the docs name them (without it, a page's commands from the first that
needs the shared data on are skipped). Nothing is written into the source
tree."""
import glob
import os
import re
import shlex
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ["DOCKBENCH_CLI"]
SHARED = os.environ.get("DOCKBENCH_SHARED_DATA", "")
PAGES = ["README.md"] + sorted(os.path.relpath(p, ROOT) for p in glob.glob(
    os.path.join(ROOT, "docs", "*.md")))
# `layout check` exits 3 when it ran and a layout failed a requirement
# (docs/layout.md): the command worked.
ACCEPTED = {"layout check": {0, 3}}


def commands(page):
    lines = open(os.path.join(ROOT, page)).read().split("\n")
    found, i = [], 0
    while i < len(lines):
        if re.match(r"^ {4,}dockbench ", lines[i]) and (
                i == 0 or not lines[i - 1].strip() or re.match(r"^ {4,}\S", lines[i - 1])):
            command, line = lines[i].strip(), i + 1
            while command.endswith("\\") and i + 1 < len(lines):
                i += 1
                command = command[:-1] + " " + lines[i].strip()
            found.append((line, command))
        i += 1
    return found


DOCUMENTED = [(page, commands(page)) for page in PAGES if commands(page)]


def test_the_docs_have_commands():
    assert sum(len(c) for _, c in DOCUMENTED) >= 10


@pytest.mark.parametrize("page, page_commands", DOCUMENTED, ids=[p for p, _ in DOCUMENTED])
def test_every_documented_command_runs(page, page_commands, tmp_path):
    work = tmp_path / "repo"
    work.mkdir()
    os.symlink(os.path.join(ROOT, "fixtures"), work / "fixtures")
    if SHARED:
        (tmp_path / "shared").mkdir()
        os.symlink(SHARED, tmp_path / "shared" / "data")
    ran = 0
    for line, command in page_commands:
        where = f"{page}:{line}: {command}"
        if "../shared/" in command and not SHARED:
            break  # and the page's later commands, which may need its outputs
        words = shlex.split(command)
        kind = " ".join(words[1:3]) if words[1] == "layout" else words[1]
        # The shell expands the globs, as for a user; dockbench is the build's.
        run = subprocess.run(["bash", "-c", CLI + command[len("dockbench"):]], cwd=work,
                             capture_output=True, text=True, timeout=600)
        assert run.returncode in ACCEPTED.get(kind, {0}), \
            f"{where}\nexit {run.returncode}: {run.stderr[-2000:]}"
        ran += 1
    if not SHARED and ran == 0:
        pytest.skip("every command of the page needs DOCKBENCH_SHARED_DATA")
    # The source tree got nothing: every output went to the scratch folder.
    assert not os.path.exists(os.path.join(ROOT, "fixtures", "ring8.yaml"))
