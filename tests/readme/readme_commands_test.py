"""ctest readme.commands: the README's `thermodem ...` commands cannot go stale. Every command line
of README.md (its indented code blocks, continuation lines joined, and its inline code spans)
that calls `thermodem SUBCOMMAND` must name a subcommand of `thermodem --help`, and every
option it uses (`--out`, `--matrix-E/-nu/-alpha` as three) must be one that `thermodem
SUBCOMMAND --help` lists. The cheap ones of the code blocks (bounds, keys, --help) are run and
must exit 0; `thermodem keys`' output must be docs/scenarios.md. Prints what it checked.
Usage: /usr/bin/python3 readme_commands_test.py THERMODEM SOURCE_DIR"""
import re
import shlex
import subprocess
import sys

CHEAP = {"bounds", "keys"}  # run as written: no files read or written, well under a second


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


def main(binary, source):
    readme = open(f"{source}/README.md", encoding="utf-8").read()
    top = subprocess.run([binary, "--help"], capture_output=True, text=True, check=True).stdout
    subcommands = set(re.findall(r"^\s{2}([a-z][a-z-]*)\s", re.split(r"(?i)subcommands:", top)[-1], re.M))
    helps, failures, checked, ran = {}, [], 0, 0
    for line, command, in_block in commands(readme):
        words = command.split()
        sub = words[1] if len(words) > 1 else ""
        if sub.startswith("-"):
            continue  # `thermodem --help` and the like
        if sub not in subcommands:
            if in_block or re.fullmatch(r"[a-z][a-z-]*", sub):
                if sub not in ("writes", "does", "build", "process", "processes"):  # prose: "thermodem writes"
                    failures.append(f"README.md:{line}: `{command}`: no subcommand '{sub}' "
                                    f"(thermodem --help lists {', '.join(sorted(subcommands))})")
            continue
        if sub not in helps:
            helps[sub] = subprocess.run([binary, sub, "--help"], capture_output=True, text=True).stdout
        known = set(re.findall(r"--[A-Za-z][A-Za-z0-9-]*", helps[sub]))
        for opt in options(command):
            checked += 1
            if opt not in known:
                failures.append(f"README.md:{line}: `{command}`: thermodem {sub} has no option {opt} "
                                f"(its --help lists {', '.join(sorted(known))})")
        if in_block and sub in CHEAP and ">" not in command:
            r = subprocess.run([binary, *shlex.split(command)[1:]], capture_output=True, text=True, cwd=source)
            ran += 1
            if r.returncode != 0:
                failures.append(f"README.md:{line}: `{command}` exited {r.returncode}: {r.stderr.strip()}")
    keys = subprocess.run([binary, "keys"], capture_output=True, text=True, check=True).stdout
    if keys != open(f"{source}/docs/scenarios.md", encoding="utf-8").read():
        failures.append("docs/scenarios.md is not `thermodem keys` (regenerate: build/bin/thermodem keys > docs/scenarios.md)")
    for f in failures:
        print("FAIL:", f)
    print(f"README.md: {len(commands(readme))} thermodem command lines, {checked} options checked against "
          f"--help, {ran} cheap commands run")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
