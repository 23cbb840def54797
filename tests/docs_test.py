#!/usr/bin/python3
"""Executable documentation: runs the command blocks of README.md and docs/.

Usage: docs_test.py BUILD_DIR SOURCE_DIR [FILE.md...]

Every fenced block of shell commands (no language, or sh/bash/shell/console)
in README.md, docs/*.md and docs/*/*.md with a line that calls segcrush,
build/segcrush, mpirun, python3, /usr/bin/python3 or cmake is run, one
command line after another, in one scratch directory per document that holds
links to the source tree's cases/, docs/, validation/, scripts/, bench/ and
to the build directory as build/ (so the commands run exactly as written
from the repository's top), with `segcrush` and `python3` on PATH meaning
build/segcrush and Debian's /usr/bin/python3. Each command must exit 0.

An HTML comment on the line before a block's opening fence changes what is
done with it (README.md and docs/index.md say the same to writers):

  <!-- docs-test: skip REASON -->   shown, not run; listed with the reason
  <!-- docs-test: t_end T -->       run with --set time.t_end=T added to every
                                    `segcrush run`, `sweep`, `workprec`,
                                    `convergence` and `check` (a shown block
                                    too long for the suite)
  <!-- docs-test: exit N -->        every command in it must exit N instead
  <!-- docs-test: output -->        what the command block before it prints:
                                    every line of it must be a line of that
                                    output (stdout and stderr), where `...`
                                    stands for any text
  <!-- docs-test: file NAME -->     the block's text is written to NAME in
                                    the scratch directory (a scene or sweep
                                    file the following commands use)
  <!-- docs-test: synopsis -->      usage lines: each must be a line of
                                    `segcrush --help` (build/ dropped)
  <!-- docs-test: same-as FILE -->  the block is FILE of the repository
                                    without its leading comment lines

Several settings may share one comment, separated by `;`. An unknown setting
is an error, and so is a block whose output check follows no command block.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

PROGRAMS = ("segcrush", "build/segcrush", "mpirun", "python3", "/usr/bin/python3", "cmake")
SHELL_LANGS = ("", "sh", "bash", "shell", "console")
SHORTENED = ("run", "sweep", "workprec", "convergence", "check")
MARKER = re.compile(r"^\s*<!--\s*docs-test:\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^(\s*)```\s*([A-Za-z0-9_+-]*)\s*$")
LINKED = ("cases", "docs", "validation", "scripts", "bench", "tests")
TIMEOUT = 120


class Block:
    def __init__(self, path, line, lang, text, settings):
        self.path, self.line, self.lang, self.text, self.settings = path, line, lang, text, settings

    def where(self):
        return "%s:%d" % (self.path, self.line)


def parse_settings(s, where):
    out = {}
    for part in filter(None, (p.strip() for p in s.split(";"))):
        key, _, value = part.partition(" ")
        if key not in ("skip", "t_end", "exit", "output", "file", "synopsis", "same-as"):
            raise SystemExit("%s: unknown docs-test setting '%s' (allowed: skip, t_end, exit, output, file, synopsis, same-as)"
                             % (where, key))
        if key in ("skip", "t_end", "exit", "file", "same-as") and not value.strip():
            raise SystemExit("%s: docs-test setting '%s' needs a value" % (where, key))
        out[key] = value.strip()
    return out


def blocks_of(path, rel):
    lines = open(path, encoding="utf-8").read().split("\n")
    i, out = 0, []
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, lang, start = m.group(1), m.group(2), i
        settings = {}
        if start > 0:
            mm = MARKER.match(lines[start - 1])
            if mm:
                settings = parse_settings(mm.group(1), "%s:%d" % (rel, start))
        body = []
        i += 1
        while i < len(lines) and not re.match(r"^\s*```\s*$", lines[i]):
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        out.append(Block(rel, start + 1, lang, "\n".join(body) + ("\n" if body else ""), settings))
        i += 1
    return out


def command_lines(text):
    """The block's commands: continuation lines joined, comments dropped."""
    cmds, cur = [], ""
    for raw in text.split("\n"):
        line = raw.rstrip()
        if cur:
            line = cur + " " + line.lstrip()
            cur = ""
        if line.endswith("\\"):
            cur = line[:-1].rstrip()
            continue
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        cmds.append(strip_comment(line).strip())
    return cmds


def strip_comment(line):
    """The line without a trailing `# comment` (a # after a blank, outside quotes)."""
    quote = None
    for k, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and k > 0 and line[k - 1] in " \t":
            return line[:k].rstrip()
    return line


def first_word(cmd):
    words = cmd.split()
    while words and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", words[0]):
        words = words[1:]  # VAR=value before the command
    return words[0] if words else ""


def is_command_block(b):
    return b.lang in SHELL_LANGS and any(first_word(c) in PROGRAMS for c in command_lines(b.text))


def shorten(cmd, t_end):
    """--set time.t_end=T after `segcrush SUB` (before a trailing comment is dropped already)."""
    words = cmd.split()
    for k, w in enumerate(words[:-1]):
        if w.endswith("segcrush") and words[k + 1] in SHORTENED:
            return cmd + " --set time.t_end=" + t_end
    return cmd


def line_matches(expected, actual_lines):
    pat = re.compile("^" + ".*".join(re.escape(p) for p in expected.strip().split("...")) + "$")
    return any(pat.match(a.strip()) for a in actual_lines)


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    files = sys.argv[3:] or (["README.md"] + sorted(glob.glob("docs/*.md", root_dir=src))
                             + sorted(glob.glob("docs/*/*.md", root_dir=src)))
    shim = tempfile.mkdtemp(prefix="docs_test_bin.")
    os.symlink(os.path.join(build, "segcrush"), os.path.join(shim, "segcrush"))
    os.symlink("/usr/bin/python3", os.path.join(shim, "python3"))
    env = dict(os.environ)
    env["PATH"] = shim + ":" + env.get("PATH", "/usr/bin:/bin")
    # mpirun in a container runs as root on 2 cores: allowed and oversubscribed
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_rmaps_base_oversubscribe": "1"})
    help_text = subprocess.run([os.path.join(build, "segcrush"), "--help"], capture_output=True, text=True).stdout
    help_lines = [re.sub(r"^usage:\s*", "", l).strip() for l in help_text.split("\n")]

    mpi = shutil.which("mpirun") is not None and os.path.exists(os.path.join(build, "segcrush_mpi.so"))
    # a sanitizer build (tests/CMakeLists.txt sets this): mpirun's ranks and
    # python3 loading libsegcrush.so lack the sanitizers' runtime and options
    sanitized = os.environ.get("SEGCRUSH_DOCS_SANITIZED") == "1"
    failures, ran, skipped, checked = [], 0, [], 0
    t0 = time.monotonic()
    for rel in files:
        scratch = tempfile.mkdtemp(prefix="docs_test.")
        for d in LINKED:
            os.symlink(os.path.join(src, d), os.path.join(scratch, d))
        os.symlink(build, os.path.join(scratch, "build"))
        last_output, last_where = None, None
        for b in blocks_of(os.path.join(src, rel), rel):
            s = b.settings
            if "file" in s:
                dest = os.path.join(scratch, s["file"])
                os.makedirs(os.path.dirname(dest), exist_ok=True)
                if os.path.islink(os.path.dirname(dest)) or os.path.realpath(dest).startswith(src + os.sep):
                    failures.append("%s: docs-test file %s would land in the source tree" % (b.where(), s["file"]))
                    continue
                with open(dest, "w") as f:
                    f.write(b.text)
                continue
            if "output" in s:
                checked += 1
                if last_output is None:
                    failures.append("%s: an output check after no command block" % b.where())
                    continue
                actual = last_output.split("\n")
                for exp in b.text.split("\n"):
                    if exp.strip() and not line_matches(exp, actual):
                        failures.append("%s: the output shown is not what %s printed: missing line\n    %s\n  it printed:\n    %s"
                                        % (b.where(), last_where, exp.strip(), "\n    ".join(actual)))
                last_output = None
                continue
            if "same-as" in s:
                checked += 1
                lines = open(os.path.join(src, s["same-as"]), encoding="utf-8").read().split("\n")
                while lines and lines[0].startswith("#"):
                    lines.pop(0)
                if "\n".join(lines).strip() != b.text.strip():
                    failures.append("%s: the block is not %s without its comment header" % (b.where(), s["same-as"]))
                continue
            if "synopsis" in s:
                checked += 1
                for c in command_lines(b.text):
                    u = re.sub(r"^build/segcrush", "segcrush", c)
                    if u not in help_lines:
                        failures.append("%s: the usage line\n    %s\n  is not in segcrush --help" % (b.where(), u))
                continue
            if not is_command_block(b):
                continue
            if "skip" in s:
                skipped.append("%s: %s" % (b.where(), s["skip"]))
                continue
            if sanitized and any(first_word(c) == "mpirun" or "PYTHONPATH=" in c for c in command_lines(b.text)):
                skipped.append("%s: calls mpirun or the Python module, which a sanitizer build cannot run "
                               "(the release suite runs it)" % b.where())
                continue
            if not mpi and any(first_word(c) == "mpirun" for c in command_lines(b.text)):
                skipped.append("%s: calls mpirun, and this build has no MPI module (segcrush_mpi.so)" % b.where())
                continue
            ran += 1
            want = int(s.get("exit", "0"))
            out = []
            for c in command_lines(b.text):
                cmd = shorten(c, s["t_end"]) if "t_end" in s else c
                bt = time.monotonic()
                try:
                    p = subprocess.run(["bash", "-c", cmd], cwd=scratch, env=env, capture_output=True, text=True, timeout=TIMEOUT)
                    rc, text = p.returncode, p.stdout + p.stderr
                except subprocess.TimeoutExpired:
                    rc, text = "timeout (%d s)" % TIMEOUT, ""
                out.append(text)
                print("  %-5s %5.1f s  %s" % (rc, time.monotonic() - bt, cmd))
                if rc != want:
                    failures.append("%s: `%s` exited %s, the docs say %d:\n    %s"
                                    % (b.where(), cmd, rc, want, text.strip().replace("\n", "\n    ")))
            last_output, last_where = "".join(out), b.where()
        shutil.rmtree(scratch, ignore_errors=True)
    shutil.rmtree(shim, ignore_errors=True)
    print("docs_test: %d command blocks run, %d outputs and synopses compared, %d blocks skipped, %.1f s"
          % (ran, checked, len(skipped), time.monotonic() - t0))
    for sk in skipped:
        print("  skipped %s" % sk)
    for f in failures:
        print("FAIL " + f)
    if ran == 0:
        print("FAIL no command block found (is SOURCE_DIR the repository?)")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
