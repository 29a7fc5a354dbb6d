"""ctest readme.commands: the README's `thermodem ...` commands cannot go stale. Every command line
of README.md (its indented code blocks, continuation lines joined, and its inline code spans)
that calls `thermodem SUBCOMMAND` must name a subcommand of `thermodem --help`, and every
option it uses (`--out`, `--matrix-E/-nu/-alpha` as three) must be one that `thermodem
SUBCOMMAND --help` lists; so must those of docs/runs.md and docs/studies.md, where the README's
command reference went. The cheap ones of the code blocks (bounds, keys) are run and must
exit 0, and so must the code blocks' `run` (on a tiny sample), `inspect` and `export` lines whose
inputs are there; `thermodem keys`' output must be docs/scenarios.md. Prints what it checked.
Usage: /usr/bin/python3 readme_commands_test.py THERMODEM SOURCE_DIR"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

CHEAP = {"bounds", "keys"}  # run as written: no files read or written, well under a second
# Run in a scratch folder (scenarios/ linked), in the README's order, when the files they name
# exist there: `run` on a tiny sample (TINY and the first stage's ramp at 1 K per iteration),
# the others as written. resume, branch, replay, pack, sweep runs: checked against --help only.
RUNNABLE = {"run", "inspect", "export"}
TINY = ["sample.build.elements=200", "sample.build.box_side_m=5.972e-4", "sample.inclusions.mean_radius_m=150e-6"]
RAMP = {"dilatometry": "dT_per_iteration_K", "schedule": "max_dT_per_iteration_K"}
DOCS = ["docs/runs.md", "docs/studies.md"]  # their command lines are checked against --help too


def commands(readme):
    """[(line number, command text from `thermodem` on, in a code block?)]."""
    found = []
    lines = readme.split("\n")
    k = 0
    while k < len(lines):
        line = lines[k]
        start = k + 1
        if line.startswith("    ") and "thermodem " in line:
            text = line
            while text.rstrip().endswith("\\") and k + 1 < len(lines):
                k += 1
                text = text.rstrip()[:-1] + " " + lines[k].strip()
            text = re.sub(r"\s#.*$", "", text)  # a trailing comment
            m = re.search(r"(?:^|[\s/])thermodem (\S.*)$", text)
            if m:
                found.append((start, "thermodem " + m.group(1).strip(), True))
        else:
            for span in re.findall(r"`(thermodem [^`]+)`", line):
                found.append((start, span.replace("\\|", "|"), False))
        k += 1
    return found


def options(command):
    """The long options a command line names: --a/-b/-c is --a, --a's stem with -b and -c."""
    out = []
    for token in re.findall(r"--[A-Za-z][A-Za-z0-9-]*(?:/-[A-Za-z0-9]+)*", command):
        first, *rest = token.split("/")
        out.append(first)
        stem = first.rsplit("-", 1)[0]
        out += [stem + r for r in rest]
    return out


def tiny(args, source):
    """`run` ARGS with the tiny sample's overrides (None: a scenario this cannot shrink)."""
    scenario = next((a for a in args[1:] if a.endswith(".yaml")), "scenarios/default.yaml")
    try:
        text = open(os.path.join(source, scenario), encoding="utf-8").read()
    except OSError:
        return None
    m = re.search(r"^stages:\s*\n\s*- (\w+):", text, re.M)
    if not m or m.group(1) not in RAMP or "sample:\n  build:" not in text:
        return None
    sets = TINY + [f"stages[0].{m.group(1)}.{RAMP[m.group(1)]}=1.0"]
    return args + [w for s in sets for w in ("--set", s)] + ["--threads", "1", "--quiet"]


def run_blocks(binary, source, found, failures):
    """Runs the code blocks' runnable commands in a scratch folder; returns (run, skipped)."""
    work = tempfile.mkdtemp(prefix="thermodem-readme-")
    os.symlink(os.path.join(source, "scenarios"), os.path.join(work, "scenarios"))
    ran, skipped = [], []
    try:
        for line, command, in_block in found:
            args = shlex.split(command)[1:]
            if not in_block or not args or args[0] not in RUNNABLE or ">" in command:
                continue
            if args[0] == "run":
                args = tiny(args, source)
            paths = [a for a in (args or [])[1:] if "/" in a and not a.startswith("-")
                     and not any(a == v for k, v in zip(args, args[1:]) if k in ("--out", "--set"))]
            if args is None:
                skipped.append(f"README.md:{line}")
                continue
            # A file under a folder an earlier command made must be there: the README says it is.
            missing = [p for p in paths if not os.path.exists(os.path.join(work, p))]
            written = [p for p in missing if os.path.isdir(os.path.join(work, p.split("/")[0]))]
            for p in written:
                failures.append(f"README.md:{line}: `{command}`: {p} does not exist after the commands before it")
            if missing:
                skipped.append(f"README.md:{line}")
                continue
            r = subprocess.run([binary, *args], capture_output=True, text=True, cwd=work)
            ran.append(f"README.md:{line}: thermodem {' '.join(args[:4])} ...")
            if r.returncode != 0:
                failures.append(f"README.md:{line}: `{command}` (on a tiny sample: {' '.join(args)}) exited "
                                f"{r.returncode}: {r.stderr.strip()}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return ran, skipped


def check_lines(binary, source, name, subcommands, helps, failures):
    """Checks NAME's command lines against --help (and runs README's cheap ones); (options checked, run)."""
    checked, ran = 0, 0
    for line, command, in_block in commands(open(f"{source}/{name}", encoding="utf-8").read()):
        words = command.split()
        sub = words[1] if len(words) > 1 else ""
        if sub.startswith("-"):
            continue  # `thermodem --help` and the like
        if sub not in subcommands:
            if in_block or re.fullmatch(r"[a-z][a-z-]*", sub):
                if sub not in ("writes", "does", "build", "process", "processes"):  # prose: "thermodem writes"
                    failures.append(f"{name}:{line}: `{command}`: no subcommand '{sub}' "
                                    f"(thermodem --help lists {', '.join(sorted(subcommands))})")
            continue
        if sub not in helps:
            helps[sub] = subprocess.run([binary, sub, "--help"], capture_output=True, text=True).stdout
        known = set(re.findall(r"--[A-Za-z][A-Za-z0-9-]*", helps[sub]))
        for opt in options(command):
            checked += 1
            if opt not in known:
                failures.append(f"{name}:{line}: `{command}`: thermodem {sub} has no option {opt} "
                                f"(its --help lists {', '.join(sorted(known))})")
        if name == "README.md" and in_block and sub in CHEAP and ">" not in command:
            r = subprocess.run([binary, *shlex.split(command)[1:]], capture_output=True, text=True, cwd=source)
            ran += 1
            if r.returncode != 0:
                failures.append(f"{name}:{line}: `{command}` exited {r.returncode}: {r.stderr.strip()}")
    return checked, ran


def main(binary, source):
    readme = open(f"{source}/README.md", encoding="utf-8").read()
    top = subprocess.run([binary, "--help"], capture_output=True, text=True, check=True).stdout
    subcommands = set(re.findall(r"^\s{2}([a-z][a-z-]*)\s", re.split(r"(?i)subcommands:", top)[-1], re.M))
    helps, failures = {}, []
    checked, ran = check_lines(binary, source, "README.md", subcommands, helps, failures)
    for doc in DOCS:  # the documents README's commands moved to: checked against --help, not run
        checked += check_lines(binary, source, doc, subcommands, helps, failures)[0]
    ran_blocks, skipped = run_blocks(binary, source, commands(readme), failures)
    for r in ran_blocks:
        print("ran", r)
    keys = subprocess.run([binary, "keys"], capture_output=True, text=True, check=True).stdout
    if keys != open(f"{source}/docs/scenarios.md", encoding="utf-8").read():
        failures.append("docs/scenarios.md is not `thermodem keys` (regenerate: build/bin/thermodem keys > docs/scenarios.md)")
    for f in failures:
        print("FAIL:", f)
    print(f"README.md and {', '.join(DOCS)}: {len(commands(readme))} README command lines, {checked} options checked against "
          f"--help, {ran} cheap commands run, {len(ran_blocks)} code-block commands run on a tiny sample "
          f"({len(skipped)} skipped: their inputs are not there)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])))
