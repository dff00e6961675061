#!/usr/bin/env python3
"""Run every shell and Python snippet of README.md and docs/guide/*.md, so none can rot.

    scripts/check_snippets.py [--python PY] [--timeout S] [--list] [FILE[:LINE] ...]

What runs: each fenced block whose info string is `sh`, `bash`, `shell`, `console` or
`python`, from the repository's root, in the order of its page (a block may use what an
earlier block of the same page wrote; pages do not depend on each other).
- `sh`, `bash`, `shell`: the block as a script of `bash -euo pipefail`.
- `console`: the lines that start with `$ ` (and their `\\` continuation lines), the same
  way; the other lines are the output shown, not checked.
- `python`: the block alone, with the interpreter `--python` (default: this one). Shell
  blocks see that interpreter's directory first on PATH, so `python` and `pip` there are
  the same environment.
Each block has `--timeout` seconds (default 600: the first `cargo run` of a cold checkout
builds the binary). A failure is reported as `FILE:LINE` (the line of the opening fence) with
the exit code and the end of its output; the exit code is 1 when any block failed.

What is skipped: a block that names a path under `../shared/` (the EMPS benchmark data,
`../shared/data/emps/DATA_EMPS.mat`, beside a CI checkout; a fresh clone has none) is skipped
with a message when such a path does not exist.

What is shown, not run: any other info string (`text`, `rust`, `c`, `toml`, ...). `rust`
blocks of README.md are doctests of `crates/algobs` (`cargo test`). `text` is for the few
commands a CI machine cannot run, each kind said where it stands in the guide
(docs/guide/reliability.md lists them): the test commands themselves (`scripts/test.sh` and
`.ci/run` run this script), the firmware's rustup target and cross toolchain (CI builds the
firmware with Debian's rustc in `scripts/firmware.sh`), criterion's benchmarks (minutes, and
a build of their own) and the two-hour PyNumDiff comparison. A fence without an info string is an error: say what a block is.

Outputs: snippets write under `out/` (ignored by git) or a temporary directory. After the
run, a tracked file that changed, or a new file that git does not ignore, is an error; so is a relative link of the
pages (or an image) that leads to no file, or to no heading of a page.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHELL = {"sh", "bash", "shell"}
RUN = SHELL | {"console", "python"}
SHARED = re.compile(r"\.\./shared/[^\s'\"`)\]]+")
FENCE = re.compile(r"^( {0,3}|\s*)(`{3,}|~{3,})\s*([^`\s]*)")


@dataclass
class Block:
    path: str  # relative to the root
    line: int  # 1-based line of the opening fence
    lang: str
    text: str


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of a Markdown file (indented ones in lists too), with their info
    string's first word; raises ValueError for a fence without one or one never closed."""
    rel = path.relative_to(ROOT).as_posix()
    out: list[Block] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = len(m.group(1)), m.group(2), m.group(3).lower()
        start = i
        if not lang:
            raise ValueError(f"{rel}:{start + 1}: a code block without an info string (write `text` for one that is shown, not run)")
        body = []
        i += 1
        while i < len(lines):
            s = lines[i]
            if s.strip().startswith(fence[0] * len(fence)) and s.strip().strip(fence[0]) == "":
                break
            body.append(s[indent:] if s[:indent].strip() == "" else s.lstrip())
            i += 1
        else:
            raise ValueError(f"{rel}:{start + 1}: a code block that is never closed")
        out.append(Block(rel, start + 1, lang, "\n".join(body) + "\n"))
        i += 1
    return out


LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def slug(heading: str) -> str:
    """A heading's anchor as GitHub makes it: lower case, punctuation but `-` and `_` dropped,
    spaces to hyphens."""
    h = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return h.replace(" ", "-")


def prose(path: Path) -> list[tuple[int, str]]:
    """The lines of a Markdown file outside its fenced blocks, numbered from 1."""
    out, fence = [], None
    for n, s in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = FENCE.match(s)
        if fence is None and m:
            fence = m.group(2)
        elif fence is not None and s.strip().startswith(fence) and s.strip().strip(fence[0]) == "":
            fence = None
        elif fence is None:
            out.append((n, s))
    return out


def anchors(path: Path) -> set[str]:
    return {slug(s.lstrip("#")) for _, s in prose(path) if re.match(r"#{1,6} ", s)}


def broken_links(pages: list[Path]) -> list[str]:
    """Relative links (and images) of the pages that lead to no file or no heading."""
    bad = []
    for page in pages:
        rel = page.relative_to(ROOT).as_posix()
        lines = dict(prose(page))
        # The prose with the blocks blanked: a link's text may span lines.
        text = "\n".join(lines.get(n, "") for n in range(1, max(lines, default=0) + 1))
        for m in LINK.finditer(text):
            target, n = m.group(1), text.count("\n", 0, m.start()) + 1
            if re.match(r"[a-z]+:", target):
                continue
            name, _, anchor = target.partition("#")
            dest = (page.parent / name).resolve() if name else page
            if not dest.exists():
                bad.append(f"{rel}:{n}: {target}: no such file")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                bad.append(f"{rel}:{n}: {target}: no heading with that anchor in {dest.relative_to(ROOT).as_posix()}")
    return bad


def console_script(text: str) -> str:
    """The commands of a console block: `$ ` lines and their continuation lines."""
    cmds, cont = [], False
    for s in text.splitlines():
        if cont:
            cmds.append(s)
        elif s.startswith("$ "):
            cmds.append(s[2:])
        else:
            continue
        cont = s.rstrip().endswith("\\")
    return "\n".join(cmds) + "\n"


def missing_shared(text: str) -> list[str]:
    """The `../shared/...` paths a block names that do not exist (from the root)."""
    paths = {p.rstrip(".,;:") for p in SHARED.findall(text)}
    return sorted(p for p in paths if not (ROOT / p).exists())


def git_state() -> set[str] | None:
    """`git status` lines (changed tracked files and files git does not ignore), or None
    outside a work tree."""
    try:
        r = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT,
                           capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return set(r.stdout.splitlines())


def tail(s: str, n: int = 25) -> str:
    lines = s.rstrip().splitlines()
    return "\n".join(("    " + x) for x in lines[-n:])


def run(block: Block, python: str, timeout: float, env: dict[str, str]) -> tuple[bool, str]:
    with tempfile.TemporaryDirectory(prefix="snippet-") as tmp:
        if block.lang == "python":
            f = Path(tmp) / "snippet.py"
            f.write_text(block.text, encoding="utf-8")
            cmd = [python, str(f)]
        else:
            f = Path(tmp) / "snippet.sh"
            f.write_text(console_script(block.text) if block.lang == "console" else block.text, encoding="utf-8")
            cmd = ["bash", "-euo", "pipefail", str(f)]
        try:
            r = subprocess.run(cmd, cwd=ROOT, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                               text=True, errors="replace", timeout=timeout)
        except subprocess.TimeoutExpired as e:
            out = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
            err = (e.stderr or b"").decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
            return False, f"timed out after {timeout:g} s\n{tail(out + err)}"
    if r.returncode != 0:
        return False, f"exit code {r.returncode}\n{tail(r.stdout + r.stderr)}"
    return True, ""


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--python", default=sys.executable, help="interpreter of the python blocks (default: this one)")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds per block (default 600: a first block may build the binary)")
    p.add_argument("--list", action="store_true", help="list the blocks and what would happen to each; run none")
    p.add_argument("only", nargs="*", help="FILE or FILE:LINE (the fence's line) to run alone; default every page")
    args = p.parse_args(argv)

    pages = [ROOT / "README.md"] + sorted((ROOT / "docs" / "guide").glob("*.md"))
    selected: dict[str, set[int] | None] = {}
    for o in args.only:
        name, _, line = o.partition(":")
        rel = (Path.cwd() / name).resolve().relative_to(ROOT).as_posix()
        if line:
            s = selected.setdefault(rel, set())
            if s is not None:
                s.add(int(line))
        else:
            selected[rel] = None
    try:
        todo = [b for page in pages for b in blocks(page)]
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if selected:
        todo = [b for b in todo if b.path in selected and (selected[b.path] is None or b.line in selected[b.path])]
    links = broken_links(pages)
    for bad in links:
        print(f"error: {bad}")

    python = shutil.which(args.python) or args.python
    env = dict(os.environ)
    env["PATH"] = str(Path(python).parent) + os.pathsep + env.get("PATH", "")
    env["PYTHONDONTWRITEBYTECODE"] = "1"

    before = git_state()
    failed, ran, skipped, shown = [], 0, 0, 0
    t0 = time.monotonic()
    for b in todo:
        where = f"{b.path}:{b.line}"
        if b.lang not in RUN:
            shown += 1
            if args.list:
                print(f"{where}  {b.lang:<8} shown, not run")
            continue
        miss = missing_shared(b.text)
        if miss:
            skipped += 1
            print(f"{where}  {b.lang:<8} skipped: {', '.join(miss)} is absent (the EMPS data sits beside a CI checkout, not in a clone)")
            continue
        if args.list:
            print(f"{where}  {b.lang:<8} runs")
            continue
        t = time.monotonic()
        ok, why = run(b, python, args.timeout, env)
        ran += 1
        dt = time.monotonic() - t
        print(f"{where}  {b.lang:<8} {'ok' if ok else 'FAILED'} ({dt:.1f} s)", flush=True)
        if not ok:
            failed.append(where)
            print(why, flush=True)
    if args.list:
        return 1 if links else 0
    if links:
        failed.append("links")
    after = git_state()
    if before is not None and after is not None and after - before:
        print("error: the snippets changed tracked files or left files git does not ignore "
              "(write under out/ or a temporary directory):")
        for s in sorted(after - before):
            print(f"    {s}")
        failed.append("the work tree")
    print(f"snippets: {ran} run, {skipped} skipped, {shown} shown only, {len(failed)} failed "
          f"({time.monotonic() - t0:.0f} s)")
    if failed:
        print("failed: " + " ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
